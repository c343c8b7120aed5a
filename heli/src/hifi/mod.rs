//! A higher-fidelity X-Cell 60 plant: the rigid body and rotor force/torque of
//! [`crate::plant`] plus effects the paper's model leaves out, each switched by
//! a parameter (0 disables):
//!
//! - first-order tip-path-plane flapping: the commanded a_s, b_s are targets
//!   reached with τ_e = 16/(γ_fb Ω) (Gavrilets 2003: γ_fb = 0.8 of the
//!   stabilizer bar, Ω = 167 rad/s, so τ_e = 0.120 s), targets limited to
//!   ±`flap_max`;
//! - first-order main/tail thrust lags and thrust limits;
//! - fuselage drag from the air velocity relative to the wind,
//!   F_i = -½ ρ S_i |v_rel| v_rel,i per body axis (S = diag(0.1, 0.22, 0.15) m²);
//! - turbulence: a first-order Gauss-Markov gust per earth axis from a seeded
//!   PRNG, piecewise constant over `turb_dt` (time events), so Co-Simulation,
//!   Model Exchange and rollback see the same gusts;
//! - sensors ([`Sensors`]): noise and latency on the outputs (Co-Simulation
//!   only, updated at communication points).
//!
//! With every effect off the derivative is [`plant_derivative`] of the same
//! inputs and the 18 rigid-body states follow the same RK4 arithmetic, so the
//! result equals [`crate::plant::Plant`] bit for bit.
//!
//! The parameters are in `params`, the rotor lags in `rotor`, the gusts in
//! `gust` (on the random numbers of `rng`) and the sensors in `sensors`; this
//! file is the plant that combines them.

mod gust;
mod params;
mod rng;
mod rotor;
mod sensors;

use nalgebra::{SVector, Scalar, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::HeliError;
use crate::integrator;
use crate::params::PlantParams;
use crate::plant::{
    self, interface_part, mass_drop_event, mass_dropped_at, plant_derivative, Coordinates, Physics,
    Plant, PlantCoordinates, PlantInputs, PlantState, PLANT_COORDINATES, PLANT_STATES,
};
use crate::real::{Dual64, Real};
use crate::so3::Quaternion;

pub use gust::Gust;
pub use params::{xcell, HiFiParams};
pub use rng::Rng;
pub use sensors::{SensorParams, Sensors};

/// Continuous states: the plant's 18, flapping (a, b), thrusts (T_m, T_t).
pub const HIFI_STATES: usize = PLANT_STATES + 4;
pub type HiFiVector = SVector<f64, HIFI_STATES>;

/// The hi-fi plant's inputs: the paper plant's and the earth-frame wind.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HiFiInputs<T: Scalar = f64> {
    pub plant: PlantInputs<T>,
    /// wind velocity, earth frame [m/s]
    pub wind: Vector3<T>,
}

impl Default for HiFiInputs {
    /// The plant's input starts, no wind.
    fn default() -> Self {
        HiFiInputs {
            plant: PlantInputs::default(),
            wind: Vector3::zeros(),
        }
    }
}

interface_part!([T: Scalar] HiFiInputs<T> => PlantInputs<T>, plant);

/// Rigid body plus rotor states.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HiFiState<T: Scalar = f64> {
    pub body: PlantState<T>,
    /// tip-path-plane flapping (a, b) [rad]
    pub flap: Vector2<T>,
    /// rotor thrusts (T_m, T_t) [N]
    pub thrust: Vector2<T>,
}

integrator::fieldwise_state!(HiFiState<T> { flap, thrust; body });

interface_part!([T: Scalar] HiFiState<T> => PlantState<T>, body);
interface_part!([] HiFiParams => PlantParams, plant);

impl HiFiState {
    /// `[p, v, R_11 … R_33, ω, a, b, T_m, T_t]`.
    pub fn to_vector(&self) -> HiFiVector {
        let mut x = HiFiVector::zeros();
        x.fixed_rows_mut::<PLANT_STATES>(0)
            .copy_from(&self.body.to_vector());
        x.fixed_rows_mut::<2>(PLANT_STATES).copy_from(&self.flap);
        x.fixed_rows_mut::<2>(PLANT_STATES + 2)
            .copy_from(&self.thrust);
        x
    }
}

/// The continuous states an outside solver integrates: the plant's
/// coordinates, then flapping (a, b) and thrusts (T_m, T_t).
pub const HIFI_COORDINATES: usize = PLANT_COORDINATES + 4;
pub type HiFiCoordinates<T = f64> = SVector<T, HIFI_COORDINATES>;

/// `body` followed by the rotor entries of `rotor`.
fn rotor_coordinates<T: Real>(
    body: &PlantCoordinates<T>,
    rotor: &HiFiState<T>,
) -> HiFiCoordinates<T> {
    let mut x = HiFiCoordinates::zeros();
    x.fixed_rows_mut::<PLANT_COORDINATES>(0).copy_from(body);
    x.fixed_rows_mut::<2>(PLANT_COORDINATES)
        .copy_from(&rotor.flap);
    x.fixed_rows_mut::<2>(PLANT_COORDINATES + 2)
        .copy_from(&rotor.thrust);
    x
}

/// Fuselage drag in the body frame from the body-frame air velocity:
/// F_i = -½ ρ S_i |v_rel| v_rel,i (Gavrilets 2003, without rotor downwash).
pub fn fuselage_drag<T: Real>(
    rho: f64,
    area: &Vector3<f64>,
    v_rel_body: &Vector3<T>,
) -> Vector3<T> {
    // |v| v is smooth at v = 0 with the derivative 0, which |v|'s own
    // derivative v/|v| (0/0 there) would not give.
    let speed = if v_rel_body.norm_squared() == T::zero() {
        T::zero()
    } else {
        v_rel_body.norm()
    };
    area.map(T::lift).component_mul(v_rel_body) * (speed * (-0.5 * rho))
}

/// The hi-fi plant with its discrete states (mass drop, gust).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HiFiPlant {
    pub params: HiFiParams,
    pub state: HiFiState,
    pub mass_dropped: bool,
    pub gust: Gust,
}

impl HiFiPlant {
    /// At p0, v0, R(euler0), ω0 like [`crate::plant::Plant::new`]; the rotor
    /// states start at the (limited) inputs `u`, i.e. in equilibrium.
    pub fn new(params: HiFiParams, t0: f64, u: &HiFiInputs) -> Result<Self, HeliError> {
        params.validate()?;
        let mut plant = HiFiPlant {
            params,
            state: HiFiState {
                body: PlantState::initial(&params.plant),
                flap: Vector2::zeros(),
                thrust: Vector2::zeros(),
            },
            mass_dropped: false,
            gust: Gust::new(&params, t0),
        };
        plant.state.flap = plant.flap_target(&u.plant);
        plant.state.thrust = plant.thrust_target(&u.plant);
        plant.handle_events(t0);
        Ok(plant)
    }

    /// Commanded flapping after the limits.
    pub fn flap_target(&self, u: &PlantInputs) -> Vector2<f64> {
        rotor::flap_target(&self.params, u)
    }

    /// Commanded thrusts after the limits.
    pub fn thrust_target(&self, u: &PlantInputs) -> Vector2<f64> {
        rotor::thrust_target(&self.params, u)
    }

    /// The rotor's actual (a, b, T_m, T_t): the lag states, or the limited
    /// commands where a lag is off.
    pub fn rotor<T: Real>(&self, x: &HiFiState<T>, u: &PlantInputs<T>) -> (Vector2<T>, Vector2<T>) {
        rotor::actual(&self.params, &x.flap, &x.thrust, u)
    }

    /// Total wind (input plus gust), earth frame.
    pub fn wind<T: Real>(&self, u: &HiFiInputs<T>) -> Vector3<T> {
        u.wind + self.gust.value.map(T::lift)
    }
}

impl Physics for HiFiPlant {
    type Params = HiFiParams;
    type Inputs<T: Real> = HiFiInputs<T>;
    type State<T: Real> = HiFiState<T>;
    /// The inputs themselves: the rotor terms follow the rotor's states.
    type Held = HiFiInputs;
    /// Whether the mass has dropped, and the gust.
    type Discrete = (bool, Gust);

    fn start(params: HiFiParams, t0: f64, u: &HiFiInputs) -> Result<Self, HeliError> {
        HiFiPlant::new(params, t0, u)
    }

    fn validate(params: &HiFiParams) -> Result<(), HeliError> {
        params.validate()
    }

    #[inline(always)]
    fn params(&self) -> &HiFiParams {
        &self.params
    }

    #[inline(always)]
    fn state(&self) -> &HiFiState {
        &self.state
    }

    #[inline(always)]
    fn state_mut(&mut self) -> &mut HiFiState {
        &mut self.state
    }

    fn discrete(&self) -> (bool, Gust) {
        (self.mass_dropped, self.gust)
    }

    fn set_discrete(&mut self, (dropped, gust): (bool, Gust)) {
        (self.mass_dropped, self.gust) = (dropped, gust);
    }

    fn mass(&self) -> f64 {
        plant::mass(&self.params.plant, self.mass_dropped)
    }

    fn derivative<T: Real>(&self, x: &HiFiState<T>, u: &HiFiInputs<T>) -> HiFiState<T> {
        let p = &self.params;
        let (flap, thrust) = self.rotor(x, &u.plant);
        let mut pu = PlantInputs {
            t_m: thrust.x,
            t_t: thrust.y,
            a_s: flap.x,
            b_s: flap.y,
            ..u.plant
        };
        if p.drag_area != Vector3::zeros() {
            let r = &x.body.r;
            let v_rel = r.transpose() * (x.body.v - self.wind(u));
            pu.f_ext += r * fuselage_drag(p.rho, &p.drag_area, &v_rel);
        }
        let (flap_rate, thrust_rate) = rotor::lag_rates(p, &x.flap, &x.thrust, &u.plant);
        HiFiState {
            body: plant_derivative(&p.plant, self.mass(), &x.body, &pu),
            flap: flap_rate,
            thrust: thrust_rate,
        }
    }

    fn hold(_params: &HiFiParams, u: &HiFiInputs) -> HiFiInputs {
        *u
    }

    fn rate(&self, x: &HiFiState, u: &HiFiInputs) -> HiFiState {
        self.derivative(x, u)
    }

    /// The next mass drop or gust sample.
    fn next_event(&self) -> Option<f64> {
        let drop = mass_drop_event(&self.params.plant, self.mass_dropped);
        match (drop, self.gust.next_sample(&self.params)) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn handle_events(&mut self, t: f64) {
        self.mass_dropped = mass_dropped_at(&self.params.plant, self.mass_dropped, t);
        self.gust.advance_to(&self.params, t);
    }

    fn start_inputs() -> HiFiInputs {
        HiFiInputs::default()
    }

    /// The plant's, no wind.
    fn zero_inputs() -> HiFiInputs {
        HiFiInputs {
            plant: Plant::zero_inputs(),
            wind: Vector3::zeros(),
        }
    }

    fn inputs_along(u: &HiFiInputs, direction: &HiFiInputs) -> HiFiInputs<Dual64> {
        HiFiInputs {
            plant: Plant::inputs_along(&u.plant, &direction.plant),
            wind: u.wind.zip_map(&direction.wind, Dual64::new),
        }
    }
}

/// The plant's coordinates, then `[a, b, T_m, T_t]`.
impl Coordinates<HIFI_COORDINATES> for HiFiPlant {
    fn coordinates(x: &HiFiState, q: &Quaternion) -> HiFiCoordinates {
        rotor_coordinates(&Plant::coordinates(&x.body, q), x)
    }

    fn from_coordinates<T: Real>(x: &HiFiCoordinates<T>) -> (HiFiState<T>, Quaternion<T>) {
        let body: PlantCoordinates<T> = x.fixed_rows::<PLANT_COORDINATES>(0).into_owned();
        let (body, q) = Plant::from_coordinates(&body);
        let state = HiFiState {
            body,
            flap: x.fixed_rows::<2>(PLANT_COORDINATES).into_owned(),
            thrust: x.fixed_rows::<2>(PLANT_COORDINATES + 2).into_owned(),
        };
        (state, q)
    }

    fn coordinate_rate<T: Real>(
        x: &HiFiState<T>,
        q: &Quaternion<T>,
        rate: &HiFiState<T>,
    ) -> HiFiCoordinates<T> {
        rotor_coordinates(&Plant::coordinate_rate(&x.body, q, &rate.body), rate)
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
    use crate::params::PlantParams;
    use crate::plant::Plant;

    /// Varying, manoeuvring inputs of step `k` (1 ms).
    fn inputs(k: usize) -> HiFiInputs {
        let t = k as f64 * 1e-3;
        HiFiInputs {
            plant: PlantInputs {
                t_m: 80.442 + 6.0 * (1.3 * t).sin(),
                t_t: 6.921 + 0.8 * (0.7 * t).cos(),
                a_s: 0.02 * (2.1 * t).sin(),
                b_s: -0.0076 + 0.015 * (1.7 * t).cos(),
                f_ext: Vector3::new(0.5 * t.sin(), -0.3, 0.2 * (3.0 * t).cos()),
                tau_ext: Vector3::new(0.01 * t.cos(), 0.0, -0.02),
            },
            wind: Vector3::new(3.0, -2.0, 0.5),
        }
    }

    #[test]
    fn all_effects_off_is_the_paper_plant() {
        let mut pp = PlantParams::default();
        pp.mass_drop_time = 4.2071; // a drop inside a step
        pp.omega0 = Vector3::new(0.1, -0.2, 0.3);
        let mut reference = Plant::new(pp, 0.0).unwrap();
        let mut hifi = HiFiPlant::new(HiFiParams::all_off(pp), 0.0, &inputs(0)).unwrap();
        let mut max_diff = 0.0f64;
        for k in 0..5000 {
            // communication steps of 2 ms, 2 substeps each
            let (t, h) = (k as f64 * 2e-3, 2e-3);
            let u = inputs(2 * k);
            reference.do_step(t, h, &u.plant).unwrap();
            hifi.do_step(t, h, &u).unwrap();
            let d = reference.state.to_vector() - hifi.state.body.to_vector();
            max_diff = max_diff.max(d.abs().max());
            assert_eq!(reference.mass(), hifi.mass());
        }
        assert!(max_diff <= 1e-12, "max diff {max_diff}");
        assert!(reference.mass_dropped && hifi.mass_dropped);
    }

    #[test]
    fn drag_opposes_the_relative_air_velocity() {
        let f = fuselage_drag(
            1.225,
            &Vector3::from(xcell::S_FUS),
            &Vector3::new(10.0, 0.0, 0.0),
        );
        assert!((f.x + 0.5 * 1.225 * 0.1 * 100.0).abs() < 1e-12);
        assert_eq!((f.y, f.z), (0.0, 0.0));
        // hovering in a 5 m/s wind along +x: pushed downwind
        let params = HiFiParams {
            drag_area: Vector3::from(xcell::S_FUS),
            ..HiFiParams::all_off(PlantParams::default())
        };
        let mut u = HiFiInputs::default();
        u.wind = Vector3::new(5.0, 0.0, 0.0);
        let plant = HiFiPlant::new(params, 0.0, &u).unwrap();
        let d = plant.derivative(&plant.state, &u);
        assert!((d.body.v.x - 0.5 * 1.225 * 0.1 * 25.0 / 8.2).abs() < 1e-12);
    }
}
