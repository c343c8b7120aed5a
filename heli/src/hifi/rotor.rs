//! The rotor's first-order lags: tip-path-plane flapping reaching the
//! commanded a_s, b_s with τ_e, and the main/tail thrusts reaching theirs,
//! each command limited first.

use nalgebra::Vector2;

use super::params::HiFiParams;
use crate::plant::PlantInputs;
use crate::real::Real;

/// |x| <= limit, or x itself when the limit is 0 (off). On the limit the
/// derivative is one-sided: that of x inside.
fn limit<T: Real>(x: T, lim: f64) -> T {
    if lim > 0.0 {
        x.clamp(T::lift(-lim), T::lift(lim))
    } else {
        x
    }
}

/// Commanded flapping after the limits.
pub(super) fn flap_target<T: Real>(params: &HiFiParams, u: &PlantInputs<T>) -> Vector2<T> {
    let lim = params.flap_max;
    Vector2::new(limit(u.a_s, lim), limit(u.b_s, lim))
}

/// Commanded thrusts after the limits.
pub(super) fn thrust_target<T: Real>(params: &HiFiParams, u: &PlantInputs<T>) -> Vector2<T> {
    Vector2::new(limit(u.t_m, params.t_m_max), limit(u.t_t, params.t_t_max))
}

/// The rotor's actual (a, b, T_m, T_t): the lag states `flap`, `thrust`, or
/// the limited commands where a lag is off.
pub(super) fn actual<T: Real>(
    params: &HiFiParams,
    flap: &Vector2<T>,
    thrust: &Vector2<T>,
    u: &PlantInputs<T>,
) -> (Vector2<T>, Vector2<T>) {
    let (ft, tt) = (flap_target(params, u), thrust_target(params, u));
    let flap = if params.flap_tau() > 0.0 { *flap } else { ft };
    let thrust = Vector2::new(
        if params.tau_t_m > 0.0 { thrust.x } else { tt.x },
        if params.tau_t_t > 0.0 { thrust.y } else { tt.y },
    );
    (flap, thrust)
}

/// Time derivatives of the lag states `flap`, `thrust`: (target - y)/τ, 0
/// where a lag is off.
pub(super) fn lag_rates<T: Real>(
    params: &HiFiParams,
    flap: &Vector2<T>,
    thrust: &Vector2<T>,
    u: &PlantInputs<T>,
) -> (Vector2<T>, Vector2<T>) {
    let lag = |tau: f64, target: T, y: T| {
        if tau > 0.0 {
            (target - y) / tau
        } else {
            T::zero()
        }
    };
    let (ft, tt) = (flap_target(params, u), thrust_target(params, u));
    let tau_e = params.flap_tau();
    (
        Vector2::new(lag(tau_e, ft.x, flap.x), lag(tau_e, ft.y, flap.y)),
        Vector2::new(
            lag(params.tau_t_m, tt.x, thrust.x),
            lag(params.tau_t_t, tt.y, thrust.y),
        ),
    )
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use crate::hifi::{HiFiInputs, HiFiParams, HiFiPlant};
    use crate::params::PlantParams;
    use crate::plant::Physics;

    #[test]
    fn flapping_reaches_its_target_with_tau_e() {
        let params = HiFiParams {
            drag_area: Vector3::zeros(),
            ..HiFiParams::all_off(PlantParams::default())
        };
        let params = HiFiParams {
            flap_tau_scale: 1.0,
            flap_max: 0.35,
            ..params
        };
        let tau = params.flap_tau();
        assert!((tau - 16.0 / (0.8 * 167.0)).abs() < 1e-15);
        assert!((tau - 0.1198).abs() < 1e-4);
        let mut u = HiFiInputs::default();
        let mut plant = HiFiPlant::new(params, 0.0, &u).unwrap();
        u.plant.a_s = 0.01;
        u.plant.b_s = 1.0; // beyond the limit
        plant.do_step(0.0, tau, &u).unwrap();
        let expect = 1.0 - (-1.0f64).exp();
        assert!((plant.state.flap.x - 0.01 * expect).abs() < 1e-9);
        assert!((plant.state.flap.y - 0.35 * expect).abs() < 1e-9);
    }

    #[test]
    fn thrust_lag_and_limit() {
        let params = HiFiParams {
            tau_t_m: 0.04,
            t_m_max: 160.0,
            ..HiFiParams::all_off(PlantParams::default())
        };
        let mut u = HiFiInputs::default();
        let mut plant = HiFiPlant::new(params, 0.0, &u).unwrap();
        assert_eq!(plant.state.thrust.x, 80.442);
        u.plant.t_m = 1000.0;
        plant.do_step(0.0, 0.04, &u).unwrap();
        let expect = 80.442 + (160.0 - 80.442) * (1.0 - (-1.0f64).exp());
        assert!(
            (plant.state.thrust.x - expect).abs() < 1e-6,
            "{}",
            plant.state.thrust.x - expect
        );
    }
}
