//! The `f64` functions std has and core lacks, in one place: with `std`
//! std's own methods (the same code and results as ever), without it libm's
//! (the firmware). Code generic over [`crate::Real`] takes the same route
//! through nalgebra's `RealField`, which uses std or libm alike.

/// `$name(x, args..)` as std's `x.$name(args..)` or libm's `$libm(x, args..)`.
macro_rules! route {
    ($($(#[$doc:meta])* $name:ident($($arg:ident),*) => $libm:ident;)+) => {$(
        $(#[$doc])*
        #[inline(always)]
        pub fn $name(x: f64 $(, $arg: f64)*) -> f64 {
            #[cfg(feature = "std")]
            {
                x.$name($($arg),*)
            }
            #[cfg(not(feature = "std"))]
            {
                libm::$libm(x $(, $arg)*)
            }
        }
    )+};
}

route! {
    /// √x, correctly rounded (IEEE 754) either way.
    sqrt() => sqrt;
    /// The smallest integer not below x.
    ceil() => ceil;
    /// atan2(x, other): the angle of the point (other, x), as `x.atan2(other)`.
    atan2(other) => atan2;
}

/// x to the integer power n, by multiplications: std's `powi`, without std
/// the repeated squaring of compiler-rt's `__powidf2`, which std's calls.
#[inline(always)]
pub fn powi(x: f64, n: i32) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powi(n)
    }
    #[cfg(not(feature = "std"))]
    {
        powi_by_squaring(x, n)
    }
}

#[cfg(any(test, not(feature = "std")))]
#[inline(always)]
fn powi_by_squaring(x: f64, n: i32) -> f64 {
    let (mut base, mut e, mut r) = (x, n.unsigned_abs(), 1.0);
    loop {
        if e & 1 == 1 {
            r *= base;
        }
        e >>= 1;
        if e == 0 {
            break;
        }
        base *= base;
    }
    if n < 0 {
        1.0 / r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::hint::black_box;

    /// The values the tests sweep: 0, subnormal, tiny to huge, either sign.
    fn sweep() -> impl Iterator<Item = f64> {
        let mut x = 1e-310;
        std::iter::from_fn(move || {
            x *= 1.0 + 1e-3;
            (x < 1e300).then_some(x)
        })
        .flat_map(|x| [x, -x])
        .chain([0.0, -0.0, f64::INFINITY, f64::NAN])
    }

    #[test]
    fn the_routes_without_std_give_the_bits_std_gives() {
        // sqrt and ceil are exact (IEEE 754 rounds sqrt correctly): the
        // firmware's libm must agree with std to the bit. atan2 is not in
        // the controller's law (only the plants' Euler angles use it).
        for x in sweep() {
            assert_eq!(libm::sqrt(x).to_bits(), x.sqrt().to_bits(), "sqrt({x})");
            assert_eq!(libm::ceil(x).to_bits(), x.ceil().to_bits(), "ceil({x})");
            for n in [-3, -1, 0, 1, 2, 3, 4, 5, 7, 8] {
                let (std, ours) = (x.powi(black_box(n)), powi_by_squaring(x, n));
                assert!(
                    std.to_bits() == ours.to_bits() || std.is_nan() && ours.is_nan(),
                    "{x}^{n}: {std} vs {ours}"
                );
            }
        }
    }
}
