//! Co-Simulation: the communication step.

use crate::intermediate;
use crate::model::Model;
use crate::status::{Status, OK};

use super::{time_eps, Instance};

impl<M: Model> Instance<M> {
    #[inline(always)]
    pub fn do_step(&mut self, f: &str, t: f64, h: f64) -> Status {
        if !(h.is_finite() && h > 0.0) {
            return self.error(format_args!("{f}: communicationStepSize {h} is not > 0"));
        }
        if !t.is_finite() || (t - self.time).abs() > time_eps(t) {
            return self.error(format_args!(
                "{f}: currentCommunicationPoint {t} does not match the FMU time {}",
                self.time
            ));
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + time_eps(stop) {
                return self.error(format_args!(
                    "{f}: a step from {t} by {h} goes past the stop time {stop}"
                ));
            }
        }
        // The address the master knows this instance by (its handle).
        let handle: *const () = (self as *const Self).cast();
        let stepped = match &mut self.intermediate {
            Some(link) if M::INTERMEDIATE_INPUTS => {
                intermediate::step(handle, link, &self.log, &mut self.model, t, h)
            }
            _ => self.model.do_step(t, h),
        };
        match stepped {
            Ok(()) => {
                self.time = t + h;
                self.warned(f, OK)
            }
            Err(e) => self.fail(format_args!(
                "{f}: step from t = {t} by h = {h} failed: {e}"
            )),
        }
    }
}
