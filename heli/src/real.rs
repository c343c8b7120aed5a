//! The scalar the physics is written over: `f64` to simulate, a dual number
//! ([`Dual64`], forward mode) to differentiate it exactly. Parameters stay
//! `f64`; states and inputs are the scalar. With `f64` each function is the
//! f64 code it always was, so simulation results do not change by a bit.

use core::ops::{Add, Div, Mul, Sub};

use nalgebra::RealField;

/// The value and one directional derivative: `re + eps ε`, `ε² = 0`.
#[cfg(feature = "std")]
pub use num_dual::Dual64;

/// A real scalar of the physics: `f64` or [`Dual64`].
pub trait Real:
    RealField
    + Copy
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
{
    /// A constant: no derivative.
    fn lift(x: f64) -> Self;
    /// The value (of a dual number, its real part): what branches test.
    fn value(self) -> f64;
    /// atan2(y, x), for a dual number with the derivative
    /// (x dy − y dx)/(x² + y²), finite wherever (x, y) ≠ 0 (num-dual's
    /// goes through y/x, which fails at x = 0).
    fn atan2_of(y: Self, x: Self) -> Self;
    /// The control law's tanh ([`crate::tanh::tanh`]), for a dual number
    /// with the derivative (1 − tanh²) dx.
    fn tanh_of(x: Self) -> Self;
}

impl Real for f64 {
    #[inline(always)]
    fn lift(x: f64) -> f64 {
        x
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn atan2_of(y: f64, x: f64) -> f64 {
        crate::float::atan2(y, x)
    }
    #[inline(always)]
    fn tanh_of(x: f64) -> f64 {
        crate::tanh::tanh(x)
    }
}

#[cfg(feature = "std")]
impl Real for Dual64 {
    #[inline]
    fn lift(x: f64) -> Dual64 {
        Dual64::from_re(x)
    }
    #[inline]
    fn value(self) -> f64 {
        self.re
    }
    #[inline]
    fn atan2_of(y: Dual64, x: Dual64) -> Dual64 {
        let r2 = x.re * x.re + y.re * y.re;
        Dual64::new(y.re.atan2(x.re), (x.re * y.eps - y.re * x.eps) / r2)
    }
    #[inline]
    fn tanh_of(x: Dual64) -> Dual64 {
        let t = crate::tanh::tanh(x.re);
        Dual64::new(t, (1.0 - t * t) * x.eps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atan2_derivative_is_finite_on_the_axes() {
        // d atan2(y, x) along (dx, dy) = (x dy − y dx)/(x² + y²)
        for (x, y) in [(0.0, 1.0), (0.0, -2.0), (-1.0, 0.5), (0.6, -0.8)] {
            let (dx, dy) = (0.3, -0.7);
            let d = Dual64::atan2_of(Dual64::new(y, dy), Dual64::new(x, dx));
            assert_eq!(d.re, f64::atan2(y, x));
            let h = 1e-6;
            let fd = (f64::atan2(y + h * dy, x + h * dx) - f64::atan2(y - h * dy, x - h * dx))
                / (2.0 * h);
            assert!((d.eps - fd).abs() < 1e-8, "({x}, {y}): {} vs {fd}", d.eps);
        }
    }
}
