//! tanh for the control law's 12 saturations per evaluation.
//!
//! libm's tanh goes through expm1 and was 27 % of the closed loop's time
//! (BENCHMARKS.md). This one is as accurate (at most 1.05 ulp from the exact
//! value over a 140 000-point sweep, libm 2.07 ulp on the same points;
//! `scripts/tanh_pade.py`) and inlines:
//!
//! - |x| < 1: the [9/10] Padé approximant at 0, i.e. Lambert's continued
//!   fraction tanh x = x / (1 + x²/(3 + x²/(5 + … x²/19))) multiplied out.
//!   Its truncation error is below 6.5e-20 relative on [0, 1]. It is written
//!   as x + x z S(z)/M(z) (z = x²) so that the rounding of the correction term,
//!   at most a quarter of the value, is damped.
//! - 1 ≤ |x| < 22: 1 − 2/(e^{2|x|} + 1), no cancellation there.
//! - |x| ≥ 22: ±1 (2/(e^{44} + 1) is below half an ulp of 1).

/// S(z) = (N(z) − M(z))/z of the Padé approximant, ascending powers.
const S: [f64; 5] = [
    -1.0 / 3.0,
    -7.0 / 285.0,
    -1.0 / 2261.0,
    -2.0 / 915_705.0,
    -1.0 / 654_729_075.0,
];

/// M(z), the approximant's denominator, ascending powers.
const M: [f64; 6] = [
    1.0,
    9.0 / 19.0,
    28.0 / 969.0,
    7.0 / 14_535.0,
    1.0 / 440_895.0,
    1.0 / 654_729_075.0,
];

/// Below this |x| the rational form is used, above it the exponential one.
const RATIONAL_LIMIT: f64 = 1.0;

/// From this |x| on, tanh x rounds to ±1.
const SATURATION: f64 = 22.0;

/// The hyperbolic tangent; odd, tanh(±0) = ±0, tanh(±∞) = ±1, NaN in, NaN out.
#[inline]
pub fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let t = if a < RATIONAL_LIMIT {
        let z = a * a;
        let s = S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * S[4])));
        let m = M[0] + z * (M[1] + z * (M[2] + z * (M[3] + z * (M[4] + z * M[5]))));
        a + a * (z * s / m)
    } else if a < SATURATION {
        1.0 - 2.0 / ((2.0 * a).exp() + 1.0)
    } else if a.is_nan() {
        return x;
    } else {
        1.0
    };
    t.copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Distance in units of the last place of `reference`.
    fn ulps(value: f64, reference: f64) -> f64 {
        let ulp = f64::from_bits(reference.abs().to_bits() + 1) - reference.abs();
        (value - reference).abs() / ulp
    }

    #[test]
    fn agrees_with_libm_to_two_ulp() {
        // Both are within ~1-2 ulp of the exact value, so within 3 of each
        // other; in practice the sweep stays below 2.
        let mut worst: f64 = 0.0;
        let mut x = 1e-12;
        while x < 30.0 {
            for v in [x, -x] {
                worst = worst.max(ulps(tanh(v), v.tanh()));
            }
            x *= 1.0 + 1e-5;
        }
        for i in 0..=200_000 {
            let v = -3.0 + 6.0 * i as f64 / 200_000.0;
            worst = worst.max(ulps(tanh(v), v.tanh()));
        }
        assert!(worst <= 2.0, "max distance from libm {worst} ulp");
    }

    #[test]
    fn matches_known_values() {
        // tanh(0.5), tanh(1), tanh(2) rounded to the nearest double (from
        // 40-digit decimal arithmetic).
        let known = [
            (0.5, 0.462_117_157_260_009_74),
            (1.0, 0.761_594_155_955_764_9),
            (2.0, 0.964_027_580_075_816_9),
        ];
        for (x, expect) in known {
            assert!(ulps(tanh(x), expect) <= 1.0, "tanh({x}) = {}", tanh(x));
            assert!(ulps(tanh(-x), -expect) <= 1.0);
        }
    }

    #[test]
    fn special_values() {
        assert_eq!(tanh(0.0).to_bits(), 0.0f64.to_bits());
        assert_eq!(tanh(-0.0).to_bits(), (-0.0f64).to_bits());
        assert_eq!(tanh(f64::INFINITY), 1.0);
        assert_eq!(tanh(f64::NEG_INFINITY), -1.0);
        assert_eq!(tanh(1e300), 1.0);
        assert_eq!(tanh(-22.0), -1.0);
        assert!(tanh(f64::NAN).is_nan());
        let tiny = f64::MIN_POSITIVE / 4.0; // subnormal
        assert_eq!(tanh(tiny), tiny);
        assert_eq!(tanh(1e-200), 1e-200);
    }

    #[test]
    fn is_odd_and_monotone() {
        let mut prev = tanh(-25.0);
        for i in 1..=500_000 {
            let x = -25.0 + 50.0 * i as f64 / 500_000.0;
            let t = tanh(x);
            assert_eq!(t, -tanh(-x));
            assert!(t >= prev, "not monotone at {x}");
            prev = t;
        }
        // Across the switch between the two forms.
        let below = f64::from_bits(RATIONAL_LIMIT.to_bits() - 1);
        assert!(tanh(below) <= tanh(RATIONAL_LIMIT));
    }
}
