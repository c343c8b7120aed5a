//! Fixed-step RK4 and the substep/event schedule both FMUs use inside doStep.

use core::ops::{Add, Mul};

use nalgebra::SMatrix;

use crate::float;
use crate::real::Real;

/// One classical RK4 step of `ẋ = f(t, x)` from `(t, x)` over `h`. `T` is
/// the state: an `SVector`, or a struct of the model's own fields with the
/// same element-wise `+` and `* f64` (the stages then stay in the layout the
/// right-hand side reads, with no conversion per stage).
pub fn rk4_step<T, E>(
    t: f64,
    h: f64,
    x: &T,
    mut f: impl FnMut(f64, &T) -> Result<T, E>,
) -> Result<T, E>
where
    T: Copy + Add<Output = T> + Mul<f64, Output = T>,
{
    let k1 = f(t, x)?;
    rk4_step_from(t, h, x, &k1, f)
}

/// RK4 with the first stage `k1 = f(t, x)` already known (it is the
/// derivative a Co-Simulation FMU evaluated for its outputs at `t`).
pub fn rk4_step_from<T, E>(
    t: f64,
    h: f64,
    x: &T,
    k1: &T,
    mut f: impl FnMut(f64, &T) -> Result<T, E>,
) -> Result<T, E>
where
    T: Copy + Add<Output = T> + Mul<f64, Output = T>,
{
    let (x, k1) = (*x, *k1);
    let half = 0.5 * h;
    let k2 = f(t + half, &(x + k1 * half))?;
    let k3 = f(t + half, &(x + k2 * half))?;
    let k4 = f(t + h, &(x + k3 * h))?;
    Ok(x + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0))
}

/// Every entry finite: a state is checked so before a step accepts it.
pub trait Finite {
    fn is_finite(&self) -> bool;
}

impl<T: Real, const R: usize, const C: usize> Finite for SMatrix<T, R, C> {
    #[inline(always)]
    fn is_finite(&self) -> bool {
        self.iter().all(|v| v.value().is_finite())
    }
}

/// `+`, `* f64` (for [`rk4_step`]) and [`Finite`] field by field on a state
/// struct whose fields are nalgebra vectors and matrices: over `f64`
/// (`Name { fields }`), or over any [`Real`] (`Name<T> { fields; nested }`,
/// the `nested` fields states of this kind themselves).
macro_rules! fieldwise_state {
    ($ty:ident { $($field:ident),+ }) => {
        impl core::ops::Add for $ty {
            type Output = $ty;
            #[inline(always)]
            fn add(self, other: $ty) -> $ty {
                $ty { $($field: self.$field + other.$field),+ }
            }
        }
        impl core::ops::Mul<f64> for $ty {
            type Output = $ty;
            #[inline(always)]
            fn mul(self, k: f64) -> $ty {
                $ty { $($field: self.$field * k),+ }
            }
        }
        impl $crate::integrator::Finite for $ty {
            #[inline(always)]
            fn is_finite(&self) -> bool {
                true $(&& $crate::integrator::Finite::is_finite(&self.$field))+
            }
        }
    };
    ($ty:ident<T> { $($field:ident),+ $(; $($nested:ident),+)? }) => {
        impl<T: $crate::real::Real> core::ops::Add for $ty<T> {
            type Output = $ty<T>;
            #[inline(always)]
            fn add(self, other: $ty<T>) -> $ty<T> {
                $ty {
                    $($field: self.$field + other.$field,)+
                    $($($nested: self.$nested + other.$nested,)+)?
                }
            }
        }
        impl<T: $crate::real::Real> core::ops::Mul<f64> for $ty<T> {
            type Output = $ty<T>;
            #[inline(always)]
            fn mul(self, k: f64) -> $ty<T> {
                $ty {
                    $($field: self.$field * T::lift(k),)+
                    $($($nested: self.$nested * k,)+)?
                }
            }
        }
        impl<T: $crate::real::Real> $crate::integrator::Finite for $ty<T> {
            #[inline(always)]
            fn is_finite(&self) -> bool {
                true $(&& $crate::integrator::Finite::is_finite(&self.$field))+
                    $($(&& $crate::integrator::Finite::is_finite(&self.$nested))+)?
            }
        }
    };
}
pub(crate) use fieldwise_state;

/// Tolerance for comparing simulation times near `t`: communication points
/// that differ by round-off are the same point.
pub fn time_eps(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// A system that advances in RK4 substeps and has time events (the mass drop,
/// the reference switch) at which a discrete state changes.
pub trait Stepper {
    type Error: From<StepTooLong>;
    /// One RK4 substep from `t` over `dt`, inputs held.
    fn substep(&mut self, t: f64, dt: f64) -> Result<(), Self::Error>;
    /// The next pending time event, if any.
    fn next_event(&self) -> Option<f64>;
    /// Apply every pending event at or before `t` (within [`time_eps`]).
    fn handle_events(&mut self, t: f64);
}

/// The most RK4 substeps one step may take (about seconds of work).
pub const MAX_SUBSTEPS: f64 = 1e7;

/// [`advance`] refused a step of `h` that would need more than
/// `max_substeps` substeps of at most `solver_step`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepTooLong {
    pub h: f64,
    pub solver_step: f64,
    pub max_substeps: f64,
}

/// Advance `system` from `t` to `t + h` in equal substeps of at most
/// `max_step`, ending a segment exactly at each time event inside the step so
/// no substep straddles a discontinuity; events at the end of the step are
/// applied before returning (so outputs at `t + h` are post-event, as in Model
/// Exchange after the event iteration).
pub fn advance<S: Stepper>(system: &mut S, t: f64, h: f64, max_step: f64) -> Result<(), S::Error> {
    // A step that needs an absurd number of substeps is an error, not a hang.
    let substeps = h / max_step;
    let feasible = substeps <= MAX_SUBSTEPS; // false for NaN too
    if !feasible {
        return Err(StepTooLong {
            h,
            solver_step: max_step,
            max_substeps: MAX_SUBSTEPS,
        }
        .into());
    }
    let t_end = t + h;
    let mut t_cur = t;
    loop {
        let eps = time_eps(t_cur);
        let seg_end = match system.next_event() {
            Some(te) if te > t_cur + eps && te < t_end - eps => te,
            _ => t_end,
        };
        let span = seg_end - t_cur;
        let n = float::ceil((span / max_step) - 1e-9).max(1.0) as usize;
        let dt = span / n as f64;
        for i in 0..n {
            system.substep(t_cur + i as f64 * dt, dt)?;
        }
        t_cur = seg_end;
        system.handle_events(t_cur);
        if seg_end == t_end {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn rk4_is_fourth_order_on_harmonic_oscillator() {
        // x'' = -x, exact x = cos t.
        let err = |h: f64| {
            let n = (1.0 / h).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for k in 0..n {
                x = rk4_step(k as f64 * h, h, &x, |_, y| {
                    Ok::<_, ()>(Vector2::new(y[1], -y[0]))
                })
                .unwrap();
            }
            (x[0] - 1f64.cos()).abs()
        };
        let ratio = err(0.02) / err(0.01);
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }

    struct Counter {
        steps: Vec<(f64, f64)>,
        event: Option<f64>,
        fired: Vec<f64>,
    }

    impl Stepper for Counter {
        type Error = StepTooLong;
        fn substep(&mut self, t: f64, dt: f64) -> Result<(), StepTooLong> {
            self.steps.push((t, dt));
            Ok(())
        }
        fn next_event(&self) -> Option<f64> {
            self.event
        }
        fn handle_events(&mut self, t: f64) {
            if let Some(te) = self.event {
                if te <= t + time_eps(t) {
                    self.fired.push(t);
                    self.event = None;
                }
            }
        }
    }

    #[test]
    fn advance_splits_at_events_and_respects_max_step() {
        let mut c = Counter {
            steps: vec![],
            event: Some(0.025),
            fired: vec![],
        };
        advance(&mut c, 0.0, 0.1, 0.01).unwrap();
        // 0 -> 0.025 in 3 substeps, 0.025 -> 0.1 in 8.
        assert_eq!(c.steps.len(), 11);
        assert!(c.steps.iter().all(|&(_, dt)| dt <= 0.01 + 1e-15));
        assert_eq!(c.fired, vec![0.025]);
        let end = c.steps.last().map(|&(t, dt)| t + dt).unwrap();
        assert!((end - 0.1).abs() < 1e-15);
        // One substep when h equals max_step, even with round-off in h.
        let mut c = Counter {
            steps: vec![],
            event: None,
            fired: vec![],
        };
        advance(&mut c, 29.999, 30.0 - 29.999, 0.001).unwrap();
        assert_eq!(c.steps.len(), 1);
        // An event at the step end fires after the step.
        let mut c = Counter {
            steps: vec![],
            event: Some(30.0),
            fired: vec![],
        };
        advance(&mut c, 29.999, 30.0 - 29.999, 0.001).unwrap();
        assert_eq!(c.steps.len(), 1);
        assert_eq!(c.fired.len(), 1);
        // A step of 1e300 s (or a tiny max_step) is refused at once.
        for (h, max_step) in [(1e300, 1e-3), (1.0, 1e-300), (1e5, 1e-3)] {
            let mut c = Counter {
                steps: vec![],
                event: None,
                fired: vec![],
            };
            let err = advance(&mut c, 0.0, h, max_step).unwrap_err();
            let expect = StepTooLong {
                h,
                solver_step: max_step,
                max_substeps: MAX_SUBSTEPS,
            };
            assert_eq!(err, expect);
            assert!(c.steps.is_empty());
        }
    }
}
