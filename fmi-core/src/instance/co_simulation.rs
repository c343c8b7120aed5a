//! Co-Simulation: the communication step.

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
        match self.model.do_step(t, h) {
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
