//! The master's side of FMI 3.0 Intermediate Update Mode, answered natively:
//! the callback an FMI 3.0 instance is created with
//! ([`intermediate_update`], its address handed to fmpy), and the
//! [`Answerer`] of the instance stepping on this thread, which sets its
//! inputs extrapolated to the time the FMU asks for.
//!
//! fmpy creates FMI 3.0 instances with a null instanceEnvironment, so the
//! callback finds its answerer through a thread-local slot that
//! [`Answerer::during`] fills for the length of one doStep.

use std::cell::Cell;
use std::ffi::c_void;
use std::panic::AssertUnwindSafe;

use crate::extrapolation::Extrapolation;
use crate::fmu::{CallFailed, Fmu};

/// What a panic in the answer reports (a defect here, not the FMU's).
const PANICKED: CallFailed = CallFailed {
    function: "heli_cosim_native's intermediate-update answer (it panicked)",
    status: 4,
};

/// What answers one instance's callbacks: the inputs it sets (the
/// requiredIntermediateVariables) and their extrapolation.
pub struct Answerer {
    inputs: Vec<u32>,
    pub extrapolation: Extrapolation,
    values: Vec<f64>,
    /// the first set the FMU refused in this step: no more sets after it,
    /// the loop raises it once the step returns
    error: Option<CallFailed>,
}

thread_local! {
    /// The answerer of the doStep running on this thread and its instance.
    static ANSWERING: Cell<Option<(*mut Answerer, *const Fmu)>> = const { Cell::new(None) };
}

impl Answerer {
    pub fn new(inputs: Vec<u32>, extrapolation: Extrapolation) -> Answerer {
        let values = vec![0.0; inputs.len()];
        Answerer {
            inputs,
            extrapolation,
            values,
            error: None,
        }
    }

    /// `step` (the instance's doStep) with this answerer answering the
    /// instance's callbacks; then the first set it refused, if any.
    pub fn during<T>(&mut self, fmu: &Fmu, step: impl FnOnce() -> T) -> (T, Option<CallFailed>) {
        let previous =
            ANSWERING.with(|slot| slot.replace(Some((self as *mut Answerer, fmu as *const Fmu))));
        let result = step();
        ANSWERING.with(|slot| slot.set(previous));
        (result, self.error.take())
    }

    fn answer(&mut self, fmu: &Fmu, time: f64) {
        if self.error.is_some() {
            return;
        }
        self.extrapolation.at(time, &mut self.values);
        if let Err(e) = fmu.set_real(&self.inputs, &self.values) {
            self.error = Some(e);
        }
    }
}

/// The fmi3IntermediateUpdateCallback of instances the native master
/// drives: sets the requested inputs through the answerer of the step in
/// progress; outside one (an FMU calling back out of turn) it does nothing.
///
/// # Safety
/// Called by an FMU from inside its fmi3DoStep, on the thread that called it.
pub unsafe extern "C" fn intermediate_update(
    _environment: *mut c_void,
    time: f64,
    set_requested: bool,
    _get_allowed: bool,
    _step_finished: bool,
    _can_return_early: bool,
    _early_return_requested: *mut bool,
    _early_return_time: *mut f64,
) {
    if !set_requested {
        return;
    }
    // Taken while it answers: a callback from inside the answer (the FMU
    // re-entered by the set) finds the slot empty.
    let Some((answerer, fmu)) = ANSWERING.with(Cell::take) else {
        return;
    };
    // A panic must not unwind into the FMU's C frames (it would abort the
    // process): it becomes the step's error.
    let answered = std::panic::catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: both pointers were registered by `Answerer::during`, which is
        // still running (the FMU calls back from inside the doStep it wraps) and
        // holds both borrowed; the slot was taken, so no second `&mut` exists.
        unsafe { (*answerer).answer(&*fmu, time) }
    }));
    if answered.is_err() {
        // SAFETY: as above; the closure that borrowed it has returned.
        unsafe { (*answerer).error = Some(PANICKED) };
    }
    ANSWERING.with(|slot| slot.set(Some((answerer, fmu))));
}
