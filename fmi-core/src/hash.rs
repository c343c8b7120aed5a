//! FNV-1a: the checksum of a serialized FMU state, the hash of the GUID
//! in its header, of an unpacked archive's folder name, and, as two
//! 64-bit halves fed field by field, the interface hash behind the GUID
//! ([`crate::table::guid`]).

/// FNV-1a, 64 bit, from `seed` (the standard offset basis for plain FNV-1a).
pub const fn fnv1a64(seed: u64, bytes: &[u8]) -> u64 {
    let mut h = seed;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

/// The standard FNV-1a-64 offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// A stable 128-bit hash fed field by field (each field length-prefixed so
/// that field boundaries cannot shift).
pub(crate) struct Hash128(pub(crate) u64, pub(crate) u64);

impl Hash128 {
    pub(crate) fn new() -> Self {
        Hash128(FNV_OFFSET, FNV_OFFSET ^ 0x9e37_79b9_7f4a_7c15)
    }
    pub(crate) fn bytes(&mut self, b: &[u8]) {
        let len = (b.len() as u64).to_le_bytes();
        self.0 = fnv1a64(fnv1a64(self.0, &len), b);
        self.1 = fnv1a64(fnv1a64(self.1, &len), b);
    }
    pub(crate) fn str(&mut self, s: &str) {
        self.bytes(s.as_bytes());
    }
    pub(crate) fn u64(&mut self, x: u64) {
        self.bytes(&x.to_le_bytes());
    }
    pub(crate) fn opt_f64(&mut self, x: Option<f64>) {
        match x {
            None => self.bytes(b"-"),
            Some(x) => self.bytes(&x.to_bits().to_le_bytes()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fnv1a64_is_the_reference_hash() {
        // The FNV-1a 64-bit test vectors of the reference implementation.
        assert_eq!(fnv1a64(FNV_OFFSET, b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a64(FNV_OFFSET, b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a64(FNV_OFFSET, b"foobar"), 0x8594_4171_f739_67e8);
    }
}
