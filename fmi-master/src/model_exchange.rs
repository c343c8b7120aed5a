//! The Model Exchange calls of a [`RawInstance`] (either version): event
//! and continuous-time mode, time, states, derivatives, event indicators.
//! Methods of the instance type of [`crate::raw`], kept apart by concept.

use std::ptr;

use crate::raw::{dispatch, mut_ptr_of, out_ptr, ptr_of, Abi, RawInstance, Status};
use crate::sys2;

// SAFETY (every `unsafe` call in this impl): `self.c` is the live component
// returned by the instantiate function of `self.fmu`, whose function
// pointers these are, used by this thread only; every buffer holds at least
// as many elements as its count (asserted by `ptr_of`/`mut_ptr_of`) or is
// null, which the layer detects.
impl RawInstance<'_> {
    pub fn enter_event_mode(&self) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.enter_event_mode)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.enter_event_mode)(self.c) }
        )
    }
    /// fmi2NewDiscreteStates / fmi3UpdateDiscreteStates (its six results in
    /// the fields of the FMI 2.0 event info; `None`: null pointers).
    pub fn new_discrete_states(&self, info: Option<&mut sys2::fmi2EventInfo>) -> Status {
        match self.fmu.abi() {
            // SAFETY: see the impl comment.
            Abi::Fmi2(f) => unsafe { (f.new_discrete_states)(self.c, out_ptr(info)) },
            Abi::Fmi3(g) => {
                let mut flags = [false; 5];
                let mut next = 0.0;
                let st = if info.is_some() {
                    let [a, b, c, d, e] = &mut flags;
                    // SAFETY: see the impl comment.
                    unsafe { (g.update_discrete_states)(self.c, a, b, c, d, e, &mut next) }
                } else {
                    let n = ptr::null_mut();
                    // SAFETY: see the impl comment.
                    unsafe { (g.update_discrete_states)(self.c, n, n, n, n, n, ptr::null_mut()) }
                };
                if let Some(info) = info {
                    let [a, b, c, d, e] = flags.map(|x| x as i32);
                    info.newDiscreteStatesNeeded = a;
                    info.terminateSimulation = b;
                    info.nominalsOfContinuousStatesChanged = c;
                    info.valuesOfContinuousStatesChanged = d;
                    info.nextEventTimeDefined = e;
                    info.nextEventTime = next;
                }
                st as Status
            }
        }
    }
    pub fn enter_continuous_time_mode(&self) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.enter_continuous_time_mode)(self.c) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.enter_continuous_time_mode)(self.c) }
        )
    }
    pub fn completed_integrator_step(
        &self,
        enter: Option<&mut i32>,
        term: Option<&mut i32>,
    ) -> Status {
        match self.fmu.abi() {
            Abi::Fmi2(f) => {
                let (a, b) = (out_ptr(enter), out_ptr(term));
                // SAFETY: see the impl comment.
                unsafe { (f.completed_integrator_step)(self.c, 1, a, b) }
            }
            Abi::Fmi3(g) => {
                let (mut e, mut t) = (false, false);
                let a = if enter.is_some() {
                    &mut e as *mut bool
                } else {
                    ptr::null_mut()
                };
                let b = if term.is_some() {
                    &mut t as *mut bool
                } else {
                    ptr::null_mut()
                };
                // SAFETY: see the impl comment.
                let st = unsafe { (g.completed_integrator_step)(self.c, true, a, b) };
                if let Some(enter) = enter {
                    *enter = e as i32;
                }
                if let Some(term) = term {
                    *term = t as i32;
                }
                st as Status
            }
        }
    }
    pub fn set_time(&self, t: f64) -> Status {
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_time)(self.c, t) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_time)(self.c, t) }
        )
    }
    pub fn set_continuous_states(&self, x: Option<&[f64]>, n: usize) -> Status {
        let p = ptr_of(&x, n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.set_continuous_states)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.set_continuous_states)(self.c, p, n) }
        )
    }
    /// fmi2GetDerivatives / fmi3GetContinuousStateDerivatives.
    pub fn get_derivatives(&self, mut x: Option<&mut [f64]>, n: usize) -> Status {
        let p = mut_ptr_of(&mut x, n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_derivatives)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_continuous_state_derivatives)(self.c, p, n) }
        )
    }
    pub fn get_event_indicators(&self, mut x: Option<&mut [f64]>, n: usize) -> Status {
        let p = mut_ptr_of(&mut x, n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_event_indicators)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_event_indicators)(self.c, p, n) }
        )
    }
    pub fn get_continuous_states(&self, mut x: Option<&mut [f64]>, n: usize) -> Status {
        let p = mut_ptr_of(&mut x, n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_continuous_states)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_continuous_states)(self.c, p, n) }
        )
    }
    pub fn get_nominals_of_continuous_states(&self, mut x: Option<&mut [f64]>, n: usize) -> Status {
        let p = mut_ptr_of(&mut x, n);
        dispatch!(
            self,
            // SAFETY: see the impl comment.
            |f| unsafe { (f.get_nominals_of_continuous_states)(self.c, p, n) },
            // SAFETY: see the impl comment.
            |g| unsafe { (g.get_nominals_of_continuous_states)(self.c, p, n) }
        )
    }
}
