//! Reference trajectories p_c with analytic ṗ_c and p̈_c.

use core::f64::consts::PI;
use nalgebra::{Scalar, Vector3};
use serde::{Deserialize, Serialize};

#[cfg(feature = "std")]
use crate::real::Dual64;
use crate::real::Real;

/// p_c, ṗ_c, p̈_c at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RefPoint<T: Scalar = f64> {
    pub p: Vector3<T>,
    pub v: Vector3<T>,
    pub a: Vector3<T>,
}

#[cfg(feature = "std")]
impl RefPoint {
    /// This point moving along `direction`: each entry the dual number
    /// (value, rate).
    pub fn along(&self, direction: &RefPoint) -> RefPoint<Dual64> {
        let dual = |a: &Vector3<f64>, b: &Vector3<f64>| a.zip_map(b, Dual64::new);
        RefPoint {
            p: dual(&self.p, &direction.p),
            v: dual(&self.v, &direction.v),
            a: dual(&self.a, &direction.a),
        }
    }
}

/// End of the lift phase of the paper's reference [s].
pub const LIFT_END: f64 = 10.0;

/// The paper's reference (Section 4): vertical lift 10 (1 - e^{-0.3 t}) for
/// t <= 10 s, then the figure-eight
/// x = 20 (1 - cos(2π(t-10)/23)), y = 10 sin(4π(t-10)/23), z as before.
/// `figure_eight` selects the branch (a discrete state switched by the time
/// event at 10 s, so both branches are evaluated exactly at the switch).
// Inlined, as are the position terms that read the point: if either were a
// call, the point would go through memory and be read back at once.
// (Generic over the time's scalar: a dual time gives ∂/∂t of the law.)
#[inline(always)]
pub fn paper_reference<T: Real>(t: T, figure_eight: bool) -> RefPoint<T> {
    let e = (t * -0.3).exp();
    let z = Vector3::new((T::one() - e) * 10.0, e * 3.0, e * -0.9);
    let (x, y) = if figure_eight {
        let w = 2.0 * PI / 23.0;
        let s = t - LIFT_END;
        let (sw, cw) = (s * w).sin_cos();
        // Double angle from the single one: one sin_cos per evaluation.
        let (s2w, c2w) = (sw * 2.0 * cw, (cw - sw) * (cw + sw));
        (
            Vector3::new((T::one() - cw) * 20.0, sw * (20.0 * w), cw * (20.0 * w * w)),
            Vector3::new(s2w * 10.0, c2w * (20.0 * w), s2w * (-40.0 * w * w)),
        )
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    RefPoint {
        p: Vector3::new(x[0], y[0], z[0]),
        v: Vector3::new(x[1], y[1], z[1]),
        a: Vector3::new(x[2], y[2], z[2]),
    }
}

/// The paper's reference at one time and branch, as [`paper_reference`]
/// gave it, kept: the controller's last RK4 stage evaluates it at a step's
/// end, where the outputs of the next communication point need it again. A
/// cache of a function of its key alone, so no part of what holds it: any
/// two are equal, and a deserialised one is empty.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ReferenceMemo(Option<(u64, bool, RefPoint)>);

impl ReferenceMemo {
    /// The point at `t` on the branch `figure_eight`.
    pub(crate) fn of(t: f64, figure_eight: bool) -> ReferenceMemo {
        let point = paper_reference(t, figure_eight);
        ReferenceMemo(Some((t.to_bits(), figure_eight, point)))
    }

    /// The point at `t` on the branch `figure_eight`, if it is the one kept.
    #[inline(always)]
    pub(crate) fn get(&self, t: f64, figure_eight: bool) -> Option<RefPoint> {
        match self.0 {
            Some((bits, eight, point)) if bits == t.to_bits() && eight == figure_eight => {
                Some(point)
            }
            _ => None,
        }
    }
}

impl PartialEq for ReferenceMemo {
    fn eq(&self, _: &ReferenceMemo) -> bool {
        true
    }
}

/// Hover at a fixed point.
pub fn hover_reference<T: Real>(p: Vector3<f64>) -> RefPoint<T> {
    RefPoint {
        p: p.map(T::lift),
        v: Vector3::zeros(),
        a: Vector3::zeros(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        for &(t, eight) in &[(3.0, false), (12.5, true), (27.0, true), (55.0, true)] {
            let d = 1e-5;
            let (a, b) = (paper_reference(t - d, eight), paper_reference(t + d, eight));
            let r = paper_reference(t, eight);
            assert!(((b.p - a.p) / (2.0 * d) - r.v).norm() < 1e-8);
            assert!(((b.v - a.v) / (2.0 * d) - r.a).norm() < 1e-8);
        }
    }

    #[test]
    fn switch_is_continuous_in_position_with_the_papers_velocity_jump() {
        let before = paper_reference(LIFT_END, false);
        let after = paper_reference(LIFT_END, true);
        assert!((before.p - after.p).norm() < 1e-12);
        let jump = (after.v - before.v).norm();
        assert!((jump - 20.0 * 2.0 * PI / 23.0).abs() < 1e-12 && (jump - 5.5).abs() < 0.05);
    }
}
