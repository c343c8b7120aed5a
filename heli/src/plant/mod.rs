//! The model-scaled helicopter of docs/model.md §3: 6-DOF rigid body
//! (3)–(6) with the paper's full nonlinear rotor force and torque (its
//! Section 2.2) and (7); what every plant is, to its step and to an FMU, in
//! `physics`.

pub(crate) mod physics;

use nalgebra::{Matrix3, SVector, Scalar, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::HeliError;
use crate::integrator::{self, time_eps};
use crate::params::{PlantParams, Rotor};
use crate::real::{Dual64, Real};
use crate::so3::{self, hat, Quaternion};
pub(crate) use physics::interface_part;
pub use physics::{Coordinates, Held, Physics, StageInputs};

/// Number of continuous states: p (3), v (3), R (9, row-major), ω (3).
pub const PLANT_STATES: usize = 18;
pub type PlantVector = SVector<f64, PLANT_STATES>;

/// p, v in the earth frame; R body -> earth; ω in the body frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState<T: Scalar = f64> {
    pub p: Vector3<T>,
    pub v: Vector3<T>,
    pub r: Matrix3<T>,
    pub omega: Vector3<T>,
}

integrator::fieldwise_state!(PlantState<T> { p, v, r, omega });

interface_part!([T: Scalar] PlantState<T>);

impl PlantState {
    /// At p0, v0, R(euler0), ω0 of `params`.
    pub fn initial(params: &PlantParams) -> Self {
        let e = params.euler0;
        PlantState {
            p: params.p0,
            v: params.v0,
            r: so3::rotation_from_euler_zyx(e.x, e.y, e.z),
            omega: params.omega0,
        }
    }

    /// State vector `[p, v, R_11 R_12 … R_33, ω]`.
    pub fn to_vector(&self) -> PlantVector {
        let mut x = PlantVector::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.p);
        x.fixed_rows_mut::<3>(3).copy_from(&self.v);
        for i in 0..3 {
            for j in 0..3 {
                x[6 + 3 * i + j] = self.r[(i, j)];
            }
        }
        x.fixed_rows_mut::<3>(15).copy_from(&self.omega);
        x
    }

    pub fn from_vector(x: &PlantVector) -> Self {
        PlantState {
            p: x.fixed_rows::<3>(0).into_owned(),
            v: x.fixed_rows::<3>(3).into_owned(),
            r: Matrix3::from_fn(|i, j| x[6 + 3 * i + j]),
            omega: x.fixed_rows::<3>(15).into_owned(),
        }
    }
}

/// The continuous states an outside solver integrates: p, v, the attitude
/// quaternion q (w, x, y, z) and ω (see [`Coordinates`]).
pub const PLANT_COORDINATES: usize = 13;
pub type PlantCoordinates<T = f64> = SVector<T, PLANT_COORDINATES>;

/// The plant's inputs: rotor commands and external force/torque.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs<T: Scalar = f64> {
    /// main-rotor thrust T_m [N]
    pub t_m: T,
    /// tail-rotor thrust T_t [N]
    pub t_t: T,
    /// longitudinal flapping a_s [rad]
    pub a_s: T,
    /// lateral flapping b_s [rad]
    pub b_s: T,
    /// external force, earth frame [N]
    pub f_ext: Vector3<T>,
    /// external torque, body frame [N m]
    pub tau_ext: Vector3<T>,
}

interface_part!([T: Scalar] PlantInputs<T>);
interface_part!([] PlantParams);

impl Default for PlantInputs {
    /// The input starts of docs/model.md §3 (Inputs and outputs): T_m = m g,
    /// T_t = τ_m / l_t at hover.
    fn default() -> Self {
        PlantInputs {
            t_m: 80.442,
            t_t: 6.921,
            a_s: 0.0,
            b_s: 0.0,
            f_ext: Vector3::zeros(),
            tau_ext: Vector3::zeros(),
        }
    }
}

/// Rotor force f and torque τ in the body frame, the paper's Section 2.2
/// (full nonlinear form, not the decomposition (8)–(9)), with τ_m, τ_t from
/// (7).
pub fn rotor_force_torque<T: Real>(rotor: &Rotor, u: &PlantInputs<T>) -> (Vector3<T>, Vector3<T>) {
    let (t_m, t_t) = (u.t_m, u.t_t);
    let (sa, ca) = u.a_s.sin_cos();
    let (sb, cb) = u.b_s.sin_cos();
    let tau_m = rotor.tau_m(t_m);
    let tau_t = rotor.tau_t(t_t);
    let f = Vector3::new(t_m * sa, -t_m * sb + t_t, t_m * cb * ca);
    let tau = Vector3::new(
        t_m * rotor.h_m * sb + u.b_s * rotor.l_b + t_t * rotor.h_t + tau_m * sa,
        t_m * rotor.l_m + t_m * rotor.h_m * sa + u.a_s * rotor.m_a + tau_t - tau_m * sb,
        -t_m * rotor.l_m * sb - t_t * rotor.l_t + tau_m * ca * cb,
    );
    (f, tau)
}

/// The forces and torques that stay constant while the inputs are held:
/// rotor f, τ (body frame) and the external force (earth) and torque (body).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Loads<T: Scalar = f64> {
    pub f: Vector3<T>,
    pub tau: Vector3<T>,
    pub f_ext: Vector3<T>,
    pub tau_ext: Vector3<T>,
}

impl<T: Real> Loads<T> {
    pub fn new(rotor: &Rotor, u: &PlantInputs<T>) -> Loads<T> {
        let (f, tau) = rotor_force_torque(rotor, u);
        Loads {
            f,
            tau,
            f_ext: u.f_ext,
            tau_ext: u.tau_ext,
        }
    }
}

/// Rigid-body right-hand side (3)–(6) under held loads:
/// ṗ = v, v̇ = -g e3 + (R f + F_ext)/m, Ṙ = R ω^×, J ω̇ = -ω^× J ω + τ + τ_ext.
pub fn rigid_body_derivative<T: Real>(
    g: f64,
    j: &Vector3<f64>,
    mass: f64,
    x: &PlantState<T>,
    loads: &Loads<T>,
) -> PlantState<T> {
    let j = j.map(T::lift);
    let j_omega = j.component_mul(&x.omega);
    let omega_dot = (-x.omega.cross(&j_omega) + loads.tau + loads.tau_ext).component_div(&j);
    PlantState {
        p: x.v,
        v: Vector3::z() * T::lift(-g) + (x.r * loads.f + loads.f_ext) * T::lift(1.0 / mass),
        r: x.r * hat(&x.omega),
        omega: omega_dot,
    }
}

/// Right-hand side of (3)–(6) with mass `mass` and the rotor terms of the
/// paper's Section 2.2 (docs/model.md §3, Dynamics).
pub fn plant_derivative<T: Real>(
    params: &PlantParams,
    mass: f64,
    x: &PlantState<T>,
    u: &PlantInputs<T>,
) -> PlantState<T> {
    let loads = Loads::new(&params.rotor, u);
    rigid_body_derivative(params.body.g, &params.body.j, mass, x, &loads)
}

/// The mass of (3): m, or m (1 - mass_drop_fraction) once `dropped`.
pub fn mass(params: &PlantParams, dropped: bool) -> f64 {
    let m = params.body.m;
    if dropped {
        m * (1.0 - params.mass_drop_fraction)
    } else {
        m
    }
}

/// The time of the mass drop while it is pending (not `dropped`, a
/// fraction other than 0).
pub fn mass_drop_event(params: &PlantParams, dropped: bool) -> Option<f64> {
    (!dropped && params.mass_drop_fraction != 0.0).then_some(params.mass_drop_time)
}

/// Whether the mass has dropped at `t`: `dropped`, or its time reached.
pub fn mass_dropped_at(params: &PlantParams, dropped: bool, t: f64) -> bool {
    dropped || mass_drop_event(params, dropped).is_some_and(|te| te <= t + time_eps(t))
}

/// The plant with its discrete state (whether the mass has dropped).
/// (`Copy`, so that its clone, an FMU state's, is one copy rather than the
/// field-wise clone derived for the generic `PlantState`.)
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub params: PlantParams,
    pub state: PlantState,
    pub mass_dropped: bool,
}

impl Plant {
    /// A plant at its initial state p0, v0, R(euler0), ω0, after validating
    /// the parameters; events at `t0` are applied.
    pub fn new(params: PlantParams, t0: f64) -> Result<Self, HeliError> {
        params.validate()?;
        let mut plant = Plant {
            params,
            state: PlantState::initial(&params),
            mass_dropped: false,
        };
        plant.handle_events(t0);
        Ok(plant)
    }

    /// ZYX Euler angles (phi, theta, psi) of R, for plots.
    pub fn euler(&self) -> (f64, f64, f64) {
        so3::euler_zyx(&self.state.r)
    }
}

impl Physics for Plant {
    type Params = PlantParams;
    type Inputs<T: Real> = PlantInputs<T>;
    type State<T: Real> = PlantState<T>;
    /// The rotor terms: the inputs are held over a step.
    type Held = Loads;
    /// Whether the mass has dropped.
    type Discrete = bool;

    fn start(params: PlantParams, t0: f64, _u: &PlantInputs) -> Result<Self, HeliError> {
        Plant::new(params, t0)
    }

    fn validate(params: &PlantParams) -> Result<(), HeliError> {
        params.validate()
    }

    #[inline(always)]
    fn params(&self) -> &PlantParams {
        &self.params
    }

    #[inline(always)]
    fn state(&self) -> &PlantState {
        &self.state
    }

    #[inline(always)]
    fn state_mut(&mut self) -> &mut PlantState {
        &mut self.state
    }

    fn discrete(&self) -> bool {
        self.mass_dropped
    }

    fn set_discrete(&mut self, dropped: bool) {
        self.mass_dropped = dropped;
    }

    #[inline(always)]
    fn mass(&self) -> f64 {
        mass(&self.params, self.mass_dropped)
    }

    fn derivative<T: Real>(&self, x: &PlantState<T>, u: &PlantInputs<T>) -> PlantState<T> {
        plant_derivative(&self.params, self.mass(), x, u)
    }

    #[inline(always)]
    fn hold(params: &PlantParams, u: &PlantInputs) -> Loads {
        Loads::new(&params.rotor, u)
    }

    #[inline(always)]
    fn rate(&self, x: &PlantState, loads: &Loads) -> PlantState {
        let body = &self.params.body;
        rigid_body_derivative(body.g, &body.j, self.mass(), x, loads)
    }

    fn next_event(&self) -> Option<f64> {
        mass_drop_event(&self.params, self.mass_dropped)
    }

    fn handle_events(&mut self, t: f64) {
        self.mass_dropped = mass_dropped_at(&self.params, self.mass_dropped, t);
    }

    fn start_inputs() -> PlantInputs {
        PlantInputs::default()
    }

    fn zero_inputs() -> PlantInputs {
        PlantInputs {
            t_m: 0.0,
            t_t: 0.0,
            a_s: 0.0,
            b_s: 0.0,
            f_ext: Vector3::zeros(),
            tau_ext: Vector3::zeros(),
        }
    }

    fn inputs_along(u: &PlantInputs, direction: &PlantInputs) -> PlantInputs<Dual64> {
        let dual = |a: &Vector3<f64>, b: &Vector3<f64>| a.zip_map(b, Dual64::new);
        PlantInputs {
            t_m: Dual64::new(u.t_m, direction.t_m),
            t_t: Dual64::new(u.t_t, direction.t_t),
            a_s: Dual64::new(u.a_s, direction.a_s),
            b_s: Dual64::new(u.b_s, direction.b_s),
            f_ext: dual(&u.f_ext, &direction.f_ext),
            tau_ext: dual(&u.tau_ext, &direction.tau_ext),
        }
    }
}

/// `[p, v, q, ω]`.
impl Coordinates<PLANT_COORDINATES> for Plant {
    fn coordinates(x: &PlantState, q: &Quaternion) -> PlantCoordinates {
        let mut c = PlantCoordinates::zeros();
        c.fixed_rows_mut::<3>(0).copy_from(&x.p);
        c.fixed_rows_mut::<3>(3).copy_from(&x.v);
        c.fixed_rows_mut::<4>(6).copy_from(q);
        c.fixed_rows_mut::<3>(10).copy_from(&x.omega);
        c
    }

    /// R = R(q/|q|).
    fn from_coordinates<T: Real>(x: &PlantCoordinates<T>) -> (PlantState<T>, Quaternion<T>) {
        let q: Quaternion<T> = x.fixed_rows::<4>(6).into_owned();
        let state = PlantState {
            p: x.fixed_rows::<3>(0).into_owned(),
            v: x.fixed_rows::<3>(3).into_owned(),
            r: so3::rotation_of_quaternion(&q),
            omega: x.fixed_rows::<3>(10).into_owned(),
        };
        (state, q)
    }

    /// ṗ, v̇, ω̇ as they are, q̇ of (5) in quaternion form.
    fn coordinate_rate<T: Real>(
        x: &PlantState<T>,
        q: &Quaternion<T>,
        rate: &PlantState<T>,
    ) -> PlantCoordinates<T> {
        let mut dx = PlantCoordinates::zeros();
        dx.fixed_rows_mut::<3>(0).copy_from(&rate.p);
        dx.fixed_rows_mut::<3>(3).copy_from(&rate.v);
        dx.fixed_rows_mut::<4>(6)
            .copy_from(&so3::quaternion_rate(q, &x.omega));
        dx.fixed_rows_mut::<3>(10).copy_from(&rate.omega);
        dx
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
    use crate::integrator::Finite;

    fn free_inputs() -> PlantInputs {
        // No rotor at all: C, D = 0 as well, so τ = 0.
        PlantInputs {
            t_m: 0.0,
            t_t: 0.0,
            ..PlantInputs::default()
        }
    }

    fn torque_free_params() -> PlantParams {
        let mut p = PlantParams::default();
        p.rotor.d_m = 0.0;
        p.rotor.d_t = 0.0;
        p.mass_drop_fraction = 0.0;
        p
    }

    #[test]
    fn rk4_on_the_state_struct_equals_rk4_on_its_vector() {
        let params = PlantParams::default();
        let plant = Plant::new(params, 0.0).unwrap();
        let mut x = plant.state;
        x.v = Vector3::new(1.5, -0.7, 0.2);
        x.omega = Vector3::new(0.4, -1.1, 0.3);
        let u = PlantInputs {
            a_s: 0.05,
            b_s: -0.03,
            ..PlantInputs::default()
        };
        let rate = |s: &PlantState| plant_derivative(&params, 8.2, s, &u);
        let by_struct = integrator::rk4_step(0.0, 1e-3, &x, |_, y| Ok::<_, ()>(rate(y))).unwrap();
        let by_vector = integrator::rk4_step(0.0, 1e-3, &x.to_vector(), |_, y| {
            Ok::<_, ()>(rate(&PlantState::from_vector(y)).to_vector())
        })
        .unwrap();
        // the same arithmetic per element, to the bit
        assert_eq!(by_struct.to_vector(), by_vector);
        assert!(by_struct.is_finite());
        let mut bad = by_struct;
        bad.r[(1, 2)] = f64::NAN;
        assert!(!bad.is_finite());
    }

    #[test]
    fn torque_free_rotation_conserves_energy_and_momentum() {
        let mut params = torque_free_params();
        params.omega0 = Vector3::new(0.3, 2.0, -0.5); // near the unstable middle axis
        let mut plant = Plant::new(params, 0.0).unwrap();
        let u = free_inputs();
        let j = params.body.j;
        let energy = |s: &PlantState| 0.5 * s.omega.dot(&j.component_mul(&s.omega));
        let momentum = |s: &PlantState| j.component_mul(&s.omega).norm();
        let (e0, h0) = (energy(&plant.state), momentum(&plant.state));
        for k in 0..10_000 {
            plant.do_step(k as f64 * 1e-3, 1e-3, &u).unwrap();
        }
        let (e1, h1) = (energy(&plant.state), momentum(&plant.state));
        assert!(
            ((e1 - e0) / e0).abs() < 1e-9,
            "energy drift {}",
            (e1 - e0) / e0
        );
        assert!(
            ((h1 - h0) / h0).abs() < 1e-9,
            "momentum drift {}",
            (h1 - h0) / h0
        );
        assert!(so3::orthonormality_error(&plant.state.r) < 1e-13);
        // Earth-frame angular momentum R J ω is conserved as a vector.
        let l0 = j.component_mul(&params.omega0);
        let l1 = plant.state.r * j.component_mul(&plant.state.omega);
        assert!((l1 - l0).norm() < 1e-8 * l0.norm());
    }

    #[test]
    fn free_fall_matches_closed_form() {
        let mut params = torque_free_params();
        params.v0 = Vector3::new(1.0, -2.0, 3.0);
        let mut plant = Plant::new(params, 0.0).unwrap();
        let u = free_inputs();
        let t_end = 2.0;
        plant.do_step(0.0, t_end, &u).unwrap();
        let g = params.body.g;
        let expected_p = params.p0 + params.v0 * t_end - 0.5 * g * t_end * t_end * Vector3::z();
        let expected_v = params.v0 - g * t_end * Vector3::z();
        assert!((plant.state.p - expected_p).norm() < 1e-12);
        assert!((plant.state.v - expected_v).norm() < 1e-12);
    }

    #[test]
    fn rk4_converges_at_fourth_order_on_the_plant() {
        // A manoeuvring plant: off-trim inputs, initial rates.
        let mut params = PlantParams::default();
        params.omega0 = Vector3::new(0.5, -0.3, 0.8);
        params.mass_drop_fraction = 0.0;
        let u = PlantInputs {
            t_m: 85.0,
            t_t: 7.5,
            a_s: 0.02,
            b_s: -0.015,
            ..PlantInputs::default()
        };
        let run = |h: f64| {
            let mut p = params;
            p.solver_step = h;
            let mut plant = Plant::new(p, 0.0).unwrap();
            plant.do_step(0.0, 1.0, &u).unwrap();
            plant.state.to_vector()
        };
        let reference = run(1e-4);
        let e1 = (run(0.04) - reference).norm();
        let e2 = (run(0.02) - reference).norm();
        let order = (e1 / e2).log2();
        assert!((3.6..4.4).contains(&order), "observed order {order}");
    }

    #[test]
    fn hover_inputs_balance_yaw_and_weight() {
        let params = PlantParams::default();
        let plant = Plant::new(params, 0.0).unwrap();
        let d = plant.derivative(&plant.state, &PlantInputs::default());
        // Weight balanced to the rounding of the start's 80.442 N.
        assert!(d.v.z.abs() < 1e-3);
        // Yaw torque balanced to the rounding of 6.921 N.
        assert!(d.omega.z.abs() < 1e-2);
    }

    #[test]
    fn mass_drops_at_its_time_exactly() {
        let mut params = PlantParams::default();
        params.mass_drop_time = 0.0255;
        let mut plant = Plant::new(params, 0.0).unwrap();
        let u = PlantInputs::default();
        plant.do_step(0.0, 0.02, &u).unwrap();
        assert!(!plant.mass_dropped);
        plant.do_step(0.02, 0.02, &u).unwrap();
        assert!(plant.mass_dropped);
        assert!((plant.mass() - 8.2 * 0.6).abs() < 1e-12);
        // Drop at t0 is applied at construction.
        params.mass_drop_time = 0.0;
        assert!(Plant::new(params, 0.0).unwrap().mass_dropped);
        params.mass_drop_fraction = 0.0;
        assert!(Plant::new(params, 0.0).unwrap().next_event().is_none());
    }
}
