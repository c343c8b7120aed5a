//! An instance's FMU states: its snapshot, and the operations behind the
//! FMI functions on FMU-state handles (save, restore, free, serialize,
//! deserialize). The snapshot and its byte format are `crate::snapshot`'s.

use std::ptr;

use super::Instance;
use crate::guard::{null_arg, out, slice, slice_mut, Handle};
use crate::model::Model;
use crate::snapshot::{deserialize, serialize, serialized_size, Snapshot, StateBox};
use crate::status::{Status, OK};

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
