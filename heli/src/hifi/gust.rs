//! Turbulence: a piecewise-constant Gauss-Markov gust per earth axis.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::params::HiFiParams;
use super::rng::Rng;
use crate::integrator::time_eps;

/// Piecewise-constant first-order Gauss-Markov gust (earth frame):
/// g_{k+1} = φ g_k + σ √(1-φ²) n_k, φ = exp(-Δ/τ), on [kΔ, (k+1)Δ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gust {
    pub value: Vector3<f64>,
    /// index k of the interval [kΔ, (k+1)Δ) `value` holds on
    pub k: i64,
    rng: Rng,
}

impl Gust {
    pub(super) fn new(params: &HiFiParams, t0: f64) -> Self {
        let mut rng = Rng::new(params.turb_seed, 1);
        let value = if params.turb_sigma > 0.0 {
            params.turb_sigma * rng.normal3() // stationary start
        } else {
            Vector3::zeros()
        };
        Gust {
            value,
            k: ((t0 + time_eps(t0)) / params.turb_dt).floor() as i64,
            rng,
        }
    }

    pub(super) fn next_sample(&self, params: &HiFiParams) -> Option<f64> {
        (params.turb_sigma > 0.0).then(|| (self.k + 1) as f64 * params.turb_dt)
    }

    pub(super) fn advance_to(&mut self, params: &HiFiParams, t: f64) {
        while let Some(ts) = self.next_sample(params) {
            if ts > t + time_eps(t) {
                break;
            }
            let phi = (-params.turb_dt / params.turb_tau).exp();
            let n = self.rng.normal3();
            self.value = phi * self.value + params.turb_sigma * (1.0 - phi * phi).sqrt() * n;
            self.k += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::hifi::{HiFiInputs, HiFiParams, HiFiPlant};
    use crate::plant::Physics;

    #[test]
    fn gusts_are_reproducible_and_independent_of_the_step() {
        let params = HiFiParams {
            turb_sigma: 1.0,
            ..HiFiParams::default()
        };
        let u = HiFiInputs::default();
        let run = |h: f64| {
            let mut p = HiFiPlant::new(params, 0.0, &u).unwrap();
            let n = (2.0 / h).round() as usize;
            for k in 0..n {
                p.do_step(k as f64 * h, h, &u).unwrap();
            }
            p
        };
        let (a, b) = (run(0.01), run(0.005));
        assert_eq!(a.gust, b.gust);
        assert_eq!(a.gust.k, 200);
        assert!(a.gust.value.norm() > 0.0);
        assert!((a.state.to_vector() - b.state.to_vector()).abs().max() < 1e-9);
        assert_eq!(run(0.01), a);
    }
}
