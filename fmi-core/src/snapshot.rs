//! FMU states, the same for FMI 2.0 and 3.0: an instance's snapshot, the
//! handle the master holds (a [`StateBox`]), and the byte format (the
//! instance's operations on handles are `crate::instance`'s).
//!
//! Bytes: magic `HELIFMU1` | format version u32 | FNV-1a-64 of the GUID u64 |
//! payload length u64 | payload (bincode 1.3, fixed-width little endian) |
//! FNV-1a-64 checksum u64 of everything before it. All integers little endian.
//! Bytes after the checksum are ignored (a master may pass a larger buffer).

use bincode::Options;
use serde::{Deserialize, Serialize};

use crate::hash::{fnv1a64, FNV_OFFSET};
use crate::machine::State;
use crate::model::Model;

pub const MAGIC: &[u8; 8] = b"HELIFMU1";
/// Raised whenever a model's serialized layout changes, so that bytes from
/// an older build are refused rather than misread.
pub const FORMAT_VERSION: u32 = 5;
const HEADER: usize = 8 + 4 + 8 + 8;
const TRAILER: usize = 8;

/// Everything of an instance that a rollback restores (not the logger
/// settings, which belong to the connection with the master).
#[derive(Clone, Serialize, Deserialize)]
#[serde(bound(
    serialize = "M: Serialize",
    deserialize = "M: serde::de::DeserializeOwned"
))]
pub struct Snapshot<M> {
    pub model: M,
    pub state: State,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
}

/// What an FMU-state handle points to. `tag` (first, `repr(C)`) is the GUID
/// hash, so a state of another model type is recognised before use.
#[repr(C)]
pub struct StateBox<M> {
    pub tag: u64,
    pub snapshot: Snapshot<M>,
}

fn options() -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
        .reject_trailing_bytes()
}

/// Size in bytes of the serialized `s`.
pub fn serialized_size<M: Model>(s: &Snapshot<M>) -> Result<usize, String> {
    let n = options()
        .serialized_size(s)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    Ok(HEADER + n as usize + TRAILER)
}

/// The serialized `s` for a model with GUID hash `guid_hash`.
pub fn serialize<M: Model>(s: &Snapshot<M>, guid_hash: u64) -> Result<Vec<u8>, String> {
    let payload = options()
        .serialize(s)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let mut out = Vec::with_capacity(HEADER + payload.len() + TRAILER);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&guid_hash.to_le_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&payload);
    let sum = fnv1a64(FNV_OFFSET, &out);
    out.extend_from_slice(&sum.to_le_bytes());
    Ok(out)
}

fn u32_at(b: &[u8], i: usize) -> u32 {
    u32::from_le_bytes(b[i..i + 4].try_into().expect("4 bytes"))
}
fn u64_at(b: &[u8], i: usize) -> u64 {
    u64::from_le_bytes(b[i..i + 8].try_into().expect("8 bytes"))
}

/// Parse bytes written by [`serialize`]; every malformation is an `Err` with
/// a message for the log.
pub fn deserialize<M: Model>(b: &[u8], guid_hash: u64) -> Result<Snapshot<M>, String> {
    if b.len() < HEADER + TRAILER {
        return Err(format!(
            "serialized FMU state is truncated: {} bytes, the header alone has {}",
            b.len(),
            HEADER + TRAILER
        ));
    }
    if &b[..8] != MAGIC {
        return Err("serialized FMU state has the wrong magic (not a HeliFMU state)".into());
    }
    let version = u32_at(b, 8);
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}, this FMU reads version {FORMAT_VERSION}"
        ));
    }
    if u64_at(b, 12) != guid_hash {
        return Err("serialized FMU state belongs to another model (GUID mismatch)".into());
    }
    let len = u64_at(b, 20);
    let expected = (HEADER + TRAILER) as u64 + len;
    if (b.len() as u64) < expected {
        return Err(format!(
            "serialized FMU state is truncated: {} bytes but its header announces {expected}",
            b.len()
        ));
    }
    // Bytes after the checksum (a larger buffer than needed) are ignored.
    let b = &b[..expected as usize];
    let body = b.len() - TRAILER;
    if fnv1a64(FNV_OFFSET, &b[..body]) != u64_at(b, body) {
        return Err("serialized FMU state is corrupted (checksum mismatch)".into());
    }
    options()
        .with_limit(len)
        .deserialize(&b[HEADER..body])
        .map_err(|e| format!("serialized FMU state cannot be decoded: {e}"))
}

#[cfg(test)]
mod tests {
    //! The byte format, and the handles of `crate::instance` over it.
    use std::ffi::CStr;
    use std::ptr;

    use super::*;
    use crate::guard::Handle;
    use crate::instance::Instance;
    use crate::logging::{LogSink, Logger};
    use crate::machine::FmuType;
    use crate::status::{Status, ERROR, OK};
    use crate::toy::{self, Toy};

    struct Silent;
    impl LogSink for Silent {
        fn log(&self, _: &CStr, _: Status, _: &CStr, _: &str) {}
    }

    const GUID_HASH: u64 = 0x1234_5678_9abc_def0;

    /// A Co-Simulation toy in Step Mode at t = 0.
    fn stepping() -> Instance<Toy> {
        let log = Logger::new(Box::new(Silent), "toy", false);
        let mut inst = Instance::new(log, FmuType::CoSimulation, GUID_HASH, Toy::new());
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert_eq!(inst.exit_initialization_mode("exit"), OK);
        inst
    }

    fn x_of(inst: &mut Instance<Toy>) -> f64 {
        let mut x = [0.0];
        assert_eq!(inst.get_real("get", &[toy::X], &mut x), OK);
        x[0]
    }

    #[test]
    fn bytes_round_trip_and_size_is_exact() {
        let mut inst = stepping();
        assert_eq!(inst.do_step("step", 0.0, 0.25), OK);
        let s = inst.snapshot();
        let bytes = serialize(&s, GUID_HASH).unwrap();
        assert_eq!(serialized_size(&s).unwrap(), bytes.len());
        let back = deserialize::<Toy>(&bytes, GUID_HASH).unwrap();
        assert_eq!((back.time, back.state), (s.time, s.state));
        assert_eq!(
            bincode::serialize(&back.model).unwrap(),
            bincode::serialize(&s.model).unwrap()
        );
        // A larger buffer than needed: the rest is ignored.
        let mut longer = bytes.clone();
        longer.extend_from_slice(&[0xAA; 16]);
        assert!(deserialize::<Toy>(&longer, GUID_HASH).is_ok());
    }

    #[test]
    fn malformed_bytes_are_refused_with_the_reason() {
        let bytes = serialize(&stepping().snapshot(), GUID_HASH).unwrap();
        let err = |b: &[u8], hash| deserialize::<Toy>(b, hash).err().unwrap();
        assert!(err(&bytes[..10], GUID_HASH).contains("truncated"));
        assert!(err(&bytes[..bytes.len() - 1], GUID_HASH).contains("truncated"));
        assert!(err(&bytes, GUID_HASH + 1).contains("another model"));
        let mut b = bytes.clone();
        b[0] ^= 1;
        assert!(err(&b, GUID_HASH).contains("magic"));
        let mut b = bytes.clone();
        b[8] = b[8].wrapping_add(1);
        assert!(err(&b, GUID_HASH).contains("format version"));
        let mut b = bytes.clone();
        b[HEADER] ^= 0x40;
        assert!(err(&b, GUID_HASH).contains("checksum"));
    }

    #[test]
    fn a_handle_saves_and_restores_the_instance() {
        let mut inst = stepping();
        let mut handle: Handle = ptr::null_mut();
        // SAFETY: `handle` is a writable slot; the handles are this instance's.
        unsafe {
            assert_eq!(inst.save_state("save", &mut handle), OK);
            assert!(!handle.is_null());
            let x0 = x_of(&mut inst);
            assert_eq!(inst.do_step("step", 0.0, 0.5), OK);
            assert_ne!(x_of(&mut inst), x0);
            assert_eq!(inst.restore_state("restore", handle), OK);
            assert_eq!(
                (x_of(&mut inst).to_bits(), inst.time()),
                (x0.to_bits(), 0.0)
            );
            // Saving again reuses the handle.
            let before = handle;
            assert_eq!(inst.save_state("save", &mut handle), OK);
            assert_eq!(handle, before);
            assert_eq!(inst.free_state("free", &mut handle), OK);
            assert!(handle.is_null());
            assert_eq!(
                inst.free_state("free", &mut handle),
                OK,
                "a null handle: nothing"
            );
        }
    }

    #[test]
    fn a_handle_of_another_model_is_refused() {
        let mut inst = stepping();
        let mut foreign = StateBox {
            tag: GUID_HASH ^ 1,
            snapshot: inst.snapshot(),
        };
        let h: Handle = (&mut foreign as *mut StateBox<Toy>).cast();
        // SAFETY: `h` points to a live box of this layout.
        unsafe {
            assert_eq!(inst.restore_state("restore", h), ERROR);
            assert_eq!(inst.restore_state("restore", ptr::null_mut()), ERROR);
        }
    }

    #[test]
    fn serialized_handles_round_trip() {
        let mut inst = stepping();
        let (mut h, mut size) = (ptr::null_mut(), 0usize);
        // SAFETY: every pointer is a live local of the stated size.
        unsafe {
            assert_eq!(inst.save_state("save", &mut h), OK);
            assert_eq!(inst.serialized_state_size("size", h, &mut size), OK);
            let mut buf = vec![0u8; size];
            assert_eq!(
                inst.serialize_state("ser", h, buf.as_mut_ptr(), size - 1),
                ERROR
            );
            assert_eq!(inst.serialize_state("ser", h, buf.as_mut_ptr(), size), OK);
            let mut back: Handle = ptr::null_mut();
            assert_eq!(
                inst.deserialize_state("de", buf.as_ptr(), size, &mut back),
                OK
            );
            assert_eq!(inst.do_step("step", 0.0, 0.5), OK);
            assert_eq!(inst.restore_state("restore", back), OK);
            assert_eq!(inst.time(), 0.0);
            assert_eq!(inst.free_state("free", &mut h), OK);
            assert_eq!(inst.free_state("free", &mut back), OK);
        }
    }
}
