//! The master's side of FMI 3.0 Intermediate Update Mode: an instance made
//! with the callback, and a step whose callbacks a handler answers (which
//! may call the instance back, as a master does).

use std::cell::Cell;
use std::ffi::{c_void, CStr};
use std::sync::Arc;

use crate::raw::{ptr_of, Abi, RawFmu, RawInstance, Status, CS};
use crate::recorder::{record3, Recorder};

/// One call of the FMU's intermediate-update callback: its arguments.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntermediateUpdate {
    pub time: f64,
    pub set_requested: bool,
    pub get_allowed: bool,
    pub step_finished: bool,
    pub can_return_early: bool,
}

/// What answers the callbacks of the step running on this thread.
type Handler<'h> = dyn FnMut(IntermediateUpdate, &RawInstance<'_>) + 'h;

thread_local! {
    /// The instance stepping in [`RawInstance::do_step_intermediate`] and
    /// its handler (erased lifetimes: both outlive the step).
    static STEPPING: Cell<Option<(*const RawInstance<'static>, *mut Handler<'static>)>> =
        const { Cell::new(None) };
}

/// The fmi3IntermediateUpdateCallback of [`RawFmu::instantiate_intermediate`].
unsafe extern "C" fn intermediate_update(
    _environment: *mut c_void,
    time: f64,
    set_requested: bool,
    get_allowed: bool,
    step_finished: bool,
    can_return_early: bool,
    _early_return_requested: *mut bool,
    _early_return_time: *mut f64,
) {
    // Outside do_step_intermediate (an FMU calling back out of turn): no
    // handler to answer, the inputs stay.
    let Some((inst, handler)) = STEPPING.with(Cell::take) else {
        return;
    };
    let update = IntermediateUpdate {
        time,
        set_requested,
        get_allowed,
        step_finished,
        can_return_early,
    };
    // SAFETY: both pointers were registered by `do_step_intermediate`, which
    // is still running (the FMU calls back from inside its fmi3DoStep) and
    // holds them borrowed; the slot was taken, so no second `&mut` exists.
    unsafe { (*handler)(update, &*inst) };
    STEPPING.with(|slot| slot.set(Some((inst, handler))));
}

impl RawFmu {
    /// FMI 3.0 Co-Simulation with Intermediate Update Mode: the callback
    /// answered by the handler of [`RawInstance::do_step_intermediate`], and
    /// `required`, the inputs the master sets there (`None`: a null pointer
    /// with `n_required`). `None` if the FMU returned null (its messages are
    /// in `rec`); panics for an FMI 2.0 FMU.
    pub fn instantiate_intermediate(
        &self,
        name: &CStr,
        required: Option<&[u32]>,
        n_required: usize,
        rec: &Arc<Recorder>,
    ) -> Option<RawInstance<'_>> {
        let Abi::Fmi3(f) = self.abi() else {
            panic!("Intermediate Update Mode is FMI 3.0");
        };
        let env = Arc::as_ptr(rec) as *mut c_void;
        // SAFETY: the strings are valid C strings alive for the call, the
        // list is null or holds `n_required` elements (asserted) read during
        // the call, the recorder (the environment) is kept alive by the
        // instance, and `callback` is a function of the master's.
        let c = unsafe {
            (f.instantiate_co_simulation)(
                name.as_ptr(),
                self.guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                false,
                false,
                false,
                false,
                ptr_of(&required, n_required),
                n_required,
                env,
                Some(record3),
                Some(intermediate_update),
            )
        };
        (!c.is_null()).then(|| RawInstance::new(self, c, rec.clone(), CS))
    }
}

impl RawInstance<'_> {
    /// fmi3DoStep with `handler` answering the FMU's intermediate-update
    /// callbacks during it (an instance of
    /// [`RawFmu::instantiate_intermediate`]); the handler may call this
    /// instance back, as a master does.
    pub fn do_step_intermediate(
        &self,
        t: f64,
        h: f64,
        handler: &mut dyn FnMut(IntermediateUpdate, &RawInstance<'_>),
    ) -> Status {
        let inst: *const RawInstance<'_> = self;
        let handler: *mut Handler<'_> = handler;
        // SAFETY: only the lifetimes are erased; the slot is cleared before
        // either borrow ends.
        let erased = unsafe {
            (
                std::mem::transmute::<*const RawInstance<'_>, *const RawInstance<'static>>(inst),
                std::mem::transmute::<*mut Handler<'_>, *mut Handler<'static>>(handler),
            )
        };
        STEPPING.with(|slot| slot.set(Some(erased)));
        let status = self.do_step(t, h);
        STEPPING.with(|slot| slot.set(None));
        status
    }
}
