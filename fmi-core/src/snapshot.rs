//! FMU states, the same for FMI 2.0 and 3.0: an instance's snapshot, the
//! handle the master holds (a [`StateBox`]), the instance's operations on
//! handles (save, restore, free, serialize, deserialize), and the byte format.
//!
//! Bytes: magic `HELIFMU1` | format version u32 | FNV-1a-64 of the GUID u64 |
//! payload length u64 | payload (bincode 1.3, fixed-width little endian) |
//! FNV-1a-64 checksum u64 of everything before it. All integers little endian.
//! Bytes after the checksum are ignored (a master may pass a larger buffer).

use std::ptr;

use bincode::Options;
use serde::{Deserialize, Serialize};

use crate::guard::{null_arg, out, slice, slice_mut, Handle};
use crate::instance::Instance;
use crate::machine::State;
use crate::model::Model;
use crate::status::{Status, OK};
use crate::table::{fnv1a64, FNV_OFFSET};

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

impl<M: Model> Instance<M> {
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            state: self.state,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
        }
    }

    /// Overwrite `s` with the current state, reusing its storage.
    pub fn snapshot_into(&self, s: &mut Snapshot<M>) {
        s.model.clone_from(&self.model);
        s.state = self.state;
        s.time = self.time;
        s.start_time = self.start_time;
        s.stop_time = self.stop_time;
        s.tolerance = self.tolerance;
    }

    /// Roll back to `s`; `Err` with the reason if it does not fit this instance.
    pub fn restore(&mut self, s: &Snapshot<M>) -> Result<(), String> {
        if !s.state.fits(self.fmu_type) {
            return Err(format!(
                "the FMU state was taken in state {} which a {:?} instance cannot have",
                s.state, self.fmu_type
            ));
        }
        self.model.clone_from(&s.model);
        self.state = s.state;
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.tolerance = s.tolerance;
        Ok(())
    }
}

/// The operations behind the FMI functions on FMU-state handles, each given
/// the calling function's name `f` for the messages.
///
/// # Safety
///
/// A handle is null or a state made by [`Instance::save_state`] or
/// [`Instance::deserialize_state`] of an instance and not yet freed; every
/// other pointer is null or valid for as many elements as its count says.
impl<M: Model> Instance<M> {
    /// The snapshot box behind `s`, `Err` (logged) if it is not one of `M`'s.
    unsafe fn state_box<'a>(
        &self,
        function: &str,
        s: Handle,
    ) -> Result<&'a mut StateBox<M>, Status> {
        if s.is_null() {
            return Err(null_arg(self, function, "FMUstate"));
        }
        let b = s.cast::<StateBox<M>>();
        if !b.is_aligned() {
            return Err(self.error(format_args!(
                "{function}: FMUstate is not a state of this FMU"
            )));
        }
        // SAFETY: a non-null FMU state handed back by the master was created by
        // `save_state`/`deserialize_state` per the contract; `tag` is the
        // first field of the `repr(C)` box, so it is readable for any such box.
        let b = unsafe { &mut *b };
        if b.tag != self.guid_hash() {
            return Err(self.error(format_args!(
                "{function}: FMUstate belongs to another model"
            )));
        }
        Ok(b)
    }

    /// Save the instance into `*slot` (a new state if null, else reused).
    pub unsafe fn save_state(&mut self, f: &str, slot: *mut Handle) -> Status {
        // SAFETY: `slot` is writable per the contract.
        let Some(slot) = (unsafe { out(slot) }) else {
            return null_arg(self, f, "FMUstate");
        };
        if slot.is_null() {
            let b = Box::new(StateBox {
                tag: self.guid_hash(),
                snapshot: self.snapshot(),
            });
            *slot = Box::into_raw(b).cast();
            return OK;
        }
        // SAFETY: a non-null `*slot` is an earlier state of this FMU.
        match unsafe { self.state_box(f, *slot) } {
            Ok(b) => {
                self.snapshot_into(&mut b.snapshot);
                OK
            }
            Err(s) => s,
        }
    }

    /// Roll the instance back to the state `s`.
    pub unsafe fn restore_state(&mut self, f: &str, s: Handle) -> Status {
        // SAFETY: `s` is a state of this FMU per the contract.
        let b = match unsafe { self.state_box(f, s) } {
            Ok(b) => b,
            Err(status) => return status,
        };
        match self.restore(&b.snapshot) {
            Ok(()) => OK,
            Err(msg) => self.error(format_args!("{f}: {msg}")),
        }
    }

    /// Free the state in `*slot` and clear it (null: nothing).
    pub unsafe fn free_state(&mut self, f: &str, slot: *mut Handle) -> Status {
        // SAFETY: `slot` is writable per the contract.
        let Some(slot) = (unsafe { out(slot) }) else {
            return null_arg(self, f, "FMUstate");
        };
        if slot.is_null() {
            return OK;
        }
        // SAFETY: a non-null `*slot` is a state of this FMU.
        if let Err(s) = unsafe { self.state_box(f, *slot) } {
            return s;
        }
        // SAFETY: checked above to be a `StateBox<M>` made by `Box::into_raw`;
        // the master frees it once, and the slot is cleared.
        drop(unsafe { Box::from_raw(slot.cast::<StateBox<M>>()) });
        *slot = ptr::null_mut();
        OK
    }

    /// The size in bytes of the serialized state `s`, into `*size`.
    pub unsafe fn serialized_state_size(&mut self, f: &str, s: Handle, size: *mut usize) -> Status {
        // SAFETY: `s` is a state of this FMU per the contract.
        let b = match unsafe { self.state_box(f, s) } {
            Ok(b) => b,
            Err(status) => return status,
        };
        // SAFETY: `size` is writable per the contract.
        let Some(size) = (unsafe { out(size) }) else {
            return null_arg(self, f, "size");
        };
        match serialized_size(&b.snapshot) {
            Ok(n) => {
                *size = n;
                OK
            }
            Err(msg) => self.error(format_args!("{f}: {msg}")),
        }
    }

    /// The state `s` serialized into the `size` bytes at `buf`.
    pub unsafe fn serialize_state(
        &mut self,
        f: &str,
        s: Handle,
        buf: *mut u8,
        size: usize,
    ) -> Status {
        // SAFETY: `s` is a state of this FMU per the contract.
        let b = match unsafe { self.state_box(f, s) } {
            Ok(b) => b,
            Err(status) => return status,
        };
        let bytes = match serialize(&b.snapshot, self.guid_hash()) {
            Ok(v) => v,
            Err(msg) => return self.error(format_args!("{f}: {msg}")),
        };
        if size < bytes.len() {
            return self.error(format_args!(
                "{f}: the buffer has {size} bytes but the state needs {} (see the serialized FMU state size)",
                bytes.len()
            ));
        }
        // SAFETY: `buf` has `size` writable bytes per the contract.
        let Some(buf) = (unsafe { slice_mut(buf, size) }) else {
            return null_arg(self, f, "serializedState");
        };
        buf[..bytes.len()].copy_from_slice(&bytes);
        OK
    }

    /// The state serialized in the `size` bytes at `bytes`, into `*slot` (a new
    /// state if null, else reused).
    pub unsafe fn deserialize_state(
        &mut self,
        f: &str,
        bytes: *const u8,
        size: usize,
        slot: *mut Handle,
    ) -> Status {
        if bytes.is_null() {
            return null_arg(self, f, "serializedState");
        }
        // SAFETY: `bytes` has `size` bytes per the contract.
        let Some(bytes) = (unsafe { slice(bytes, size) }) else {
            return null_arg(self, f, "serializedState");
        };
        // SAFETY: `slot` is writable per the contract.
        let Some(slot) = (unsafe { out(slot) }) else {
            return null_arg(self, f, "FMUstate");
        };
        let restored = match deserialize::<M>(bytes, self.guid_hash()) {
            Ok(s) => s,
            Err(msg) => return self.error(format_args!("{f}: {msg}")),
        };
        if !restored.state.fits(self.fmu_type()) {
            return self.error(format_args!(
                "{f}: the state was saved in state {} which a {:?} instance cannot have",
                restored.state,
                self.fmu_type()
            ));
        }
        if slot.is_null() {
            let b = Box::new(StateBox {
                tag: self.guid_hash(),
                snapshot: restored,
            });
            *slot = Box::into_raw(b).cast();
            return OK;
        }
        // SAFETY: a non-null `*slot` is an earlier state of this FMU.
        match unsafe { self.state_box(f, *slot) } {
            Ok(b) => {
                b.snapshot = restored;
                OK
            }
            Err(s) => s,
        }
    }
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
    use std::ffi::CStr;

    use super::*;
    use crate::logging::{LogSink, Logger};
    use crate::machine::FmuType;
    use crate::status::ERROR;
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
