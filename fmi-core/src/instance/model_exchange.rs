//! Model Exchange: event and continuous-time modes, time, continuous states,
//! derivatives, event indicators and nominals.

use crate::machine::State;
use crate::model::Model;
use crate::status::{Status, OK};

use super::Instance;

impl<M: Model> Instance<M> {
    pub fn enter_event_mode(&mut self) -> Status {
        self.state = State::EventMode;
        self.events(format_args!("event mode at t = {}", self.time));
        OK
    }

    /// fmi2NewDiscreteStates: (valuesOfContinuousStatesChanged, next time
    /// event).
    pub fn new_discrete_states(&mut self, f: &str) -> Result<(bool, Option<f64>), Status> {
        match self.model.update_discrete_states(self.time) {
            Ok(Some(next)) if !next.is_finite() => Err(self.fail(format_args!(
                "{f}: the model returned the non-finite next event time {next}"
            ))),
            Ok(next) => {
                let changed = self.model.continuous_states_changed();
                self.events(format_args!(
                    "event update at t = {}: states changed {changed}, next time event {next:?}",
                    self.time
                ));
                Ok((changed, next))
            }
            Err(e) => Err(self.fail(format_args!("{f}: {e}"))),
        }
    }

    pub fn enter_continuous_time_mode(&mut self) -> Status {
        self.state = State::ContinuousTimeMode;
        OK
    }

    pub fn set_time(&mut self, f: &str, t: f64) -> Status {
        if !t.is_finite() {
            return self.error(format_args!("{f}: time {t} is not finite"));
        }
        self.time = t;
        self.model.set_time(t);
        OK
    }

    fn check_len(
        &self,
        function: &str,
        what: &str,
        n: usize,
        expected: usize,
    ) -> Result<(), Status> {
        if n == expected {
            Ok(())
        } else {
            Err(self.error(format_args!(
                "{function}: {what} is {n} but the model has {expected}"
            )))
        }
    }

    pub fn set_continuous_states(&mut self, f: &str, x: &[f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: state {i} has the non-finite value {}",
                x[i]
            ));
        }
        match self.model.set_continuous_states(x) {
            Ok(()) => OK,
            Err(e) => self.model_error(f, &e),
        }
    }

    pub fn get_continuous_states(&mut self, f: &str, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        self.model.get_continuous_states(x);
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!("{f}: state {i} is not finite ({})", x[i]));
        }
        OK
    }

    pub fn get_derivatives(&mut self, f: &str, dx: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", dx.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        if let Err(e) = self.model.get_derivatives(dx) {
            return self.model_error(f, &e);
        }
        if let Some(i) = dx.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: derivative {i} is not finite ({})",
                dx[i]
            ));
        }
        self.warned(f, OK)
    }

    pub fn get_event_indicators(&mut self, f: &str, z: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "ni", z.len(), M::NUMBER_OF_EVENT_INDICATORS) {
            return s;
        }
        self.model.get_event_indicators(z);
        if let Some(i) = z.iter().position(|v| !v.is_finite()) {
            return self.error(format_args!(
                "{f}: event indicator {i} is not finite ({})",
                z[i]
            ));
        }
        OK
    }

    pub fn get_nominals(&mut self, f: &str, x: &mut [f64]) -> Status {
        if let Err(s) = self.check_len(f, "nx", x.len(), M::NUMBER_OF_STATES) {
            return s;
        }
        x.fill(1.0);
        OK
    }
}
