//! The Model Exchange closed loop's right-hand side, one call a solver
//! evaluation, as `heli_cosim.modelexchange.Loop.rhs` makes it: setTime on
//! both, the continuous states of each, the connected outputs propagated,
//! the derivatives of each.

use crate::coupling::Link;
use crate::fmu::{CallFailed, Fmu};

pub struct Rhs {
    pub fmus: [Fmu; 2],
    pub links: Vec<Link>,
    /// the continuous states of each instance (controller, plant)
    pub states: [usize; 2],
}

impl Rhs {
    pub fn len(&self) -> usize {
        self.states[0] + self.states[1]
    }

    /// dx of both instances at (t, x), both laid out [controller, plant].
    pub fn evaluate(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), CallFailed> {
        for fmu in &self.fmus {
            fmu.set_time(t)?;
        }
        let (xc, xp) = x.split_at(self.states[0]);
        for (fmu, x) in self.fmus.iter().zip([xc, xp]) {
            if !x.is_empty() {
                fmu.set_continuous_states(x)?;
            }
        }
        for link in &mut self.links {
            link.propagate(&self.fmus)?;
        }
        let (dc, dp) = dx.split_at_mut(self.states[0]);
        for (fmu, dx) in self.fmus.iter().zip([dc, dp]) {
            if !dx.is_empty() {
                fmu.get_derivatives(dx)?;
            }
        }
        Ok(())
    }
}
