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

use std::collections::VecDeque;

use nalgebra::{Rotation3, SVector, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::HeliError;
use crate::integrator::{self, time_eps, Stepper};
use crate::params::PlantParams;
use crate::plant::{plant_derivative, PlantInputs, PlantState, PlantVector, PLANT_STATES};
use crate::so3;

/// Continuous states: the plant's 18, flapping (a, b), thrusts (T_m, T_t).
pub const HIFI_STATES: usize = PLANT_STATES + 4;
pub type HiFiVector = SVector<f64, HIFI_STATES>;

/// Gavrilets (2003) X-Cell 60 data the effects are derived from.
pub mod xcell {
    /// main-rotor speed Ω [rad/s]
    pub const OMEGA_MR: f64 = 167.0;
    /// main-rotor radius [m]
    pub const R_MR: f64 = 0.775;
    /// Lock number of the stabilizer bar γ_fb [1]
    pub const GAMMA_FB: f64 = 0.8;
    /// tail-rotor radius [m]
    pub const R_TR: f64 = 0.13;
    /// tail/main gear ratio [1]
    pub const GEAR_TR: f64 = 4.66;
    /// air density ρ [kg/m³]
    pub const RHO: f64 = 1.225;
    /// fuselage drag areas S_x, S_y, S_z [m²]
    pub const S_FUS: [f64; 3] = [0.1, 0.22, 0.15];
}

/// The extra effects' parameters (the rigid body and rotor are `plant`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HiFiParams {
    pub plant: PlantParams,
    /// air density ρ [kg/m³]
    pub rho: f64,
    /// main-rotor speed Ω [rad/s] (for τ_e)
    pub omega_mr: f64,
    /// stabilizer-bar Lock number γ_fb [1] (for τ_e)
    pub gamma_fb: f64,
    /// multiplier of τ_e = 16/(γ_fb Ω); 0 disables the flapping dynamics [1]
    pub flap_tau_scale: f64,
    /// flapping limit |a|, |b| <= flap_max; 0 disables [rad]
    pub flap_max: f64,
    /// main-rotor thrust lag; 0 disables [s]
    pub tau_t_m: f64,
    /// tail-rotor thrust lag; 0 disables [s]
    pub tau_t_t: f64,
    /// thrust limit |T_m| <= t_m_max; 0 disables [N]
    pub t_m_max: f64,
    /// thrust limit |T_t| <= t_t_max; 0 disables [N]
    pub t_t_max: f64,
    /// fuselage drag areas (S_x, S_y, S_z), body axes; 0 disables [m²]
    pub drag_area: Vector3<f64>,
    /// gust standard deviation per earth axis; 0 disables [m/s]
    pub turb_sigma: f64,
    /// gust correlation time [s]
    pub turb_tau: f64,
    /// gust sample interval (gusts are constant in between) [s]
    pub turb_dt: f64,
    pub turb_seed: u32,
}

impl Default for HiFiParams {
    /// Gavrilets' X-Cell 60 values with the rotor and drag effects on,
    /// turbulence off.
    fn default() -> Self {
        HiFiParams {
            plant: PlantParams::default(),
            rho: xcell::RHO,
            omega_mr: xcell::OMEGA_MR,
            gamma_fb: xcell::GAMMA_FB,
            flap_tau_scale: 1.0,
            flap_max: 0.35,
            tau_t_m: 0.04,
            tau_t_t: 0.02,
            t_m_max: 160.0,
            t_t_max: 25.0,
            drag_area: Vector3::from(xcell::S_FUS),
            turb_sigma: 0.0,
            turb_tau: 1.0,
            turb_dt: 0.01,
            turb_seed: 1,
        }
    }
}

impl HiFiParams {
    /// Every extra effect switched off: the paper's plant.
    pub fn all_off(plant: PlantParams) -> Self {
        HiFiParams {
            plant,
            flap_tau_scale: 0.0,
            flap_max: 0.0,
            tau_t_m: 0.0,
            tau_t_t: 0.0,
            t_m_max: 0.0,
            t_t_max: 0.0,
            drag_area: Vector3::zeros(),
            turb_sigma: 0.0,
            ..HiFiParams::default()
        }
    }

    /// Flapping time constant τ_e = scale · 16/(γ_fb Ω) [s]; 0 when off.
    pub fn flap_tau(&self) -> f64 {
        self.flap_tau_scale * 16.0 / (self.gamma_fb * self.omega_mr)
    }

    pub fn validate(&self) -> Result<(), HeliError> {
        self.plant.validate()?;
        positive("rho", self.rho)?;
        positive("Omega_mr", self.omega_mr)?;
        positive("gamma_fb", self.gamma_fb)?;
        for (name, v) in [
            ("flap_tau_scale", self.flap_tau_scale),
            ("flap_max", self.flap_max),
            ("tau_T_m", self.tau_t_m),
            ("tau_T_t", self.tau_t_t),
            ("T_m_max", self.t_m_max),
            ("T_t_max", self.t_t_max),
            ("S_x", self.drag_area.x),
            ("S_y", self.drag_area.y),
            ("S_z", self.drag_area.z),
            ("turb_sigma", self.turb_sigma),
        ] {
            non_negative(name, v)?;
        }
        positive("turb_tau", self.turb_tau)?;
        positive("turb_dt", self.turb_dt)
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), HeliError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(HeliError::invalid(name, v, "must be finite and > 0"))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<(), HeliError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(HeliError::invalid(
            name,
            v,
            "must be finite and >= 0 (0 disables)",
        ))
    }
}

/// |x| <= limit, or x itself when the limit is 0 (off).
fn limit(x: f64, lim: f64) -> f64 {
    if lim > 0.0 {
        x.clamp(-lim, lim)
    } else {
        x
    }
}

/// The hi-fi plant's inputs: the paper plant's and the earth-frame wind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HiFiInputs {
    pub plant: PlantInputs,
    /// wind velocity, earth frame [m/s]
    pub wind: Vector3<f64>,
}

/// Rigid body plus rotor states.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HiFiState {
    pub body: PlantState,
    /// tip-path-plane flapping (a, b) [rad]
    pub flap: Vector2<f64>,
    /// rotor thrusts (T_m, T_t) [N]
    pub thrust: Vector2<f64>,
}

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

    pub fn from_vector(x: &HiFiVector) -> Self {
        let body: PlantVector = x.fixed_rows::<PLANT_STATES>(0).into_owned();
        HiFiState {
            body: PlantState::from_vector(&body),
            flap: x.fixed_rows::<2>(PLANT_STATES).into_owned(),
            thrust: x.fixed_rows::<2>(PLANT_STATES + 2).into_owned(),
        }
    }
}

/// Fuselage drag in the body frame from the body-frame air velocity:
/// F_i = -½ ρ S_i |v_rel| v_rel,i (Gavrilets 2003, without rotor downwash).
pub fn fuselage_drag(rho: f64, area: &Vector3<f64>, v_rel_body: &Vector3<f64>) -> Vector3<f64> {
    let speed = v_rel_body.norm();
    -0.5 * rho * speed * area.component_mul(v_rel_body)
}

/// SplitMix64 with Box-Muller normals: small, seedable, serialisable, and the
/// same sequence on every platform.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rng {
    state: u64,
}

impl Rng {
    pub fn new(seed: u32, stream: u64) -> Self {
        let mut r = Rng {
            state: (seed as u64) ^ stream.wrapping_mul(0x9e37_79b9_7f4a_7c15),
        };
        r.next_u64();
        r
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal sample.
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    pub fn normal3(&mut self) -> Vector3<f64> {
        Vector3::new(self.normal(), self.normal(), self.normal())
    }
}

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
    fn new(params: &HiFiParams, t0: f64) -> Self {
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

    fn next_sample(&self, params: &HiFiParams) -> Option<f64> {
        (params.turb_sigma > 0.0).then(|| (self.k + 1) as f64 * params.turb_dt)
    }

    fn advance_to(&mut self, params: &HiFiParams, t: f64) {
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
        let p = &params.plant;
        let e = p.euler0;
        let mut plant = HiFiPlant {
            params,
            state: HiFiState {
                body: PlantState {
                    p: p.p0,
                    v: p.v0,
                    r: so3::rotation_from_euler_zyx(e.x, e.y, e.z),
                    omega: p.omega0,
                },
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

    pub fn mass(&self) -> f64 {
        let m = self.params.plant.body.m;
        if self.mass_dropped {
            m * (1.0 - self.params.plant.mass_drop_fraction)
        } else {
            m
        }
    }

    /// Commanded flapping after the limits.
    pub fn flap_target(&self, u: &PlantInputs) -> Vector2<f64> {
        let lim = self.params.flap_max;
        Vector2::new(limit(u.a_s, lim), limit(u.b_s, lim))
    }

    /// Commanded thrusts after the limits.
    pub fn thrust_target(&self, u: &PlantInputs) -> Vector2<f64> {
        Vector2::new(
            limit(u.t_m, self.params.t_m_max),
            limit(u.t_t, self.params.t_t_max),
        )
    }

    /// The rotor's actual (a, b, T_m, T_t): the lag states, or the limited
    /// commands where a lag is off.
    pub fn rotor(&self, x: &HiFiState, u: &PlantInputs) -> (Vector2<f64>, Vector2<f64>) {
        let (ft, tt) = (self.flap_target(u), self.thrust_target(u));
        let flap = if self.params.flap_tau() > 0.0 {
            x.flap
        } else {
            ft
        };
        let thrust = Vector2::new(
            if self.params.tau_t_m > 0.0 {
                x.thrust.x
            } else {
                tt.x
            },
            if self.params.tau_t_t > 0.0 {
                x.thrust.y
            } else {
                tt.y
            },
        );
        (flap, thrust)
    }

    /// Total wind (input plus gust), earth frame.
    pub fn wind(&self, u: &HiFiInputs) -> Vector3<f64> {
        u.wind + self.gust.value
    }

    pub fn derivative(&self, x: &HiFiState, u: &HiFiInputs) -> HiFiState {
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
        let lag = |tau: f64, target: f64, y: f64| {
            if tau > 0.0 {
                (target - y) / tau
            } else {
                0.0
            }
        };
        let (ft, tt) = (self.flap_target(&u.plant), self.thrust_target(&u.plant));
        let tau_e = p.flap_tau();
        HiFiState {
            body: plant_derivative(&p.plant, self.mass(), &x.body, &pu),
            flap: Vector2::new(lag(tau_e, ft.x, x.flap.x), lag(tau_e, ft.y, x.flap.y)),
            thrust: Vector2::new(
                lag(p.tau_t_m, tt.x, x.thrust.x),
                lag(p.tau_t_t, tt.y, x.thrust.y),
            ),
        }
    }

    /// Co-Simulation step: RK4 substeps of at most `solver_step`, split at the
    /// mass drop and the gust samples, R re-orthonormalised after each.
    /// On error the plant is left as it was before the call.
    pub fn do_step(&mut self, t: f64, h: f64, inputs: &HiFiInputs) -> Result<(), HeliError> {
        let before = (self.state, self.mass_dropped, self.gust);
        let result = self.advance(t, h, inputs);
        if result.is_err() {
            (self.state, self.mass_dropped, self.gust) = before;
        }
        result
    }

    fn advance(&mut self, t: f64, h: f64, inputs: &HiFiInputs) -> Result<(), HeliError> {
        let max_step = self.params.plant.solver_step;
        integrator::advance(
            &mut HiFiStepper {
                plant: self,
                inputs,
            },
            t,
            h,
            max_step,
        )?;
        if !self.state.to_vector().iter().all(|v| v.is_finite()) {
            return Err(HeliError::NonFinite {
                what: "plant state",
            });
        }
        Ok(())
    }

    /// The next mass drop or gust sample.
    pub fn next_event(&self) -> Option<f64> {
        let p = &self.params.plant;
        let drop = (!self.mass_dropped && p.mass_drop_fraction != 0.0).then_some(p.mass_drop_time);
        match (drop, self.gust.next_sample(&self.params)) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    pub fn handle_events(&mut self, t: f64) {
        let p = &self.params.plant;
        if !self.mass_dropped && p.mass_drop_fraction != 0.0 && p.mass_drop_time <= t + time_eps(t)
        {
            self.mass_dropped = true;
        }
        self.gust.advance_to(&self.params, t);
    }
}

struct HiFiStepper<'a> {
    plant: &'a mut HiFiPlant,
    inputs: &'a HiFiInputs,
}

impl Stepper for HiFiStepper<'_> {
    type Error = HeliError;

    fn substep(&mut self, t: f64, dt: f64) -> Result<(), HeliError> {
        let plant = &*self.plant;
        let x = plant.state.to_vector();
        let next = integrator::rk4_step(t, dt, &x, |_, y| {
            let s = HiFiState::from_vector(y);
            Ok::<_, HeliError>(plant.derivative(&s, self.inputs).to_vector())
        })?;
        let mut s = HiFiState::from_vector(&next);
        s.body.r = so3::reorthonormalize(&s.body.r);
        self.plant.state = s;
        Ok(())
    }

    fn next_event(&self) -> Option<f64> {
        self.plant.next_event()
    }

    fn handle_events(&mut self, t: f64) {
        self.plant.handle_events(t);
    }
}

/// Sensor model parameters (Co-Simulation only).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorParams {
    /// white-noise standard deviations of p [m], v [m/s], attitude [rad]
    /// (a random rotation R exp(δ^×), δ ~ N(0, σ² I)), ω [rad/s]; 0 disables
    pub noise_p: f64,
    pub noise_v: f64,
    pub noise_att: f64,
    pub noise_omega: f64,
    /// output latency [s]; 0 disables; quantised to communication points
    pub latency: f64,
    pub seed: u32,
}

impl Default for SensorParams {
    fn default() -> Self {
        SensorParams {
            noise_p: 0.0,
            noise_v: 0.0,
            noise_att: 0.0,
            noise_omega: 0.0,
            latency: 0.0,
            seed: 2,
        }
    }
}

impl SensorParams {
    pub fn is_off(&self) -> bool {
        self.noise_p == 0.0
            && self.noise_v == 0.0
            && self.noise_att == 0.0
            && self.noise_omega == 0.0
            && self.latency == 0.0
    }

    pub fn validate(&self) -> Result<(), HeliError> {
        for (name, v) in [
            ("noise_p", self.noise_p),
            ("noise_v", self.noise_v),
            ("noise_att", self.noise_att),
            ("noise_omega", self.noise_omega),
            ("latency", self.latency),
        ] {
            non_negative(name, v)?;
        }
        Ok(())
    }
}

/// What the controller sees: the true body state delayed by `latency` (the
/// newest sample taken at a communication point at least `latency` ago) with
/// fresh noise drawn at each communication point.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Sensors {
    pub params: SensorParams,
    /// (time, true state) samples, oldest first
    history: VecDeque<(f64, PlantState)>,
    rng: Rng,
    /// the measurement at the last communication point
    pub measured: PlantState,
}

impl Clone for Sensors {
    fn clone(&self) -> Self {
        Sensors {
            params: self.params,
            history: self.history.clone(),
            rng: self.rng,
            measured: self.measured,
        }
    }

    /// Reuses the history's buffer: saving an FMU state into an existing one
    /// does not allocate.
    fn clone_from(&mut self, source: &Self) {
        self.params = source.params;
        self.history.clone_from(&source.history);
        self.rng = source.rng;
        self.measured = source.measured;
    }
}

impl Sensors {
    /// Before the first communication point after `t0` the sensors read the
    /// truth.
    pub fn new(params: SensorParams, t0: f64, truth: &PlantState) -> Self {
        let mut history = VecDeque::with_capacity(64);
        history.push_back((t0, *truth));
        Sensors {
            params,
            history,
            rng: Rng::new(params.seed, 2),
            measured: *truth,
        }
    }

    /// Record the truth at communication point `t` and form the measurement.
    pub fn sample(&mut self, t: f64, truth: &PlantState) {
        let p = self.params;
        if p.is_off() {
            self.measured = *truth;
            return;
        }
        self.history.push_back((t, *truth));
        let due = t - p.latency + time_eps(t);
        while self.history.len() > 1 && self.history[1].0 <= due {
            self.history.pop_front();
        }
        let mut m = self.history[0].1;
        if p.noise_p > 0.0 {
            m.p += p.noise_p * self.rng.normal3();
        }
        if p.noise_v > 0.0 {
            m.v += p.noise_v * self.rng.normal3();
        }
        if p.noise_att > 0.0 {
            let delta = p.noise_att * self.rng.normal3();
            m.r *= Rotation3::from_scaled_axis(delta).into_inner();
        }
        if p.noise_omega > 0.0 {
            m.omega += p.noise_omega * self.rng.normal3();
        }
        self.measured = m;
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;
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

    #[test]
    fn sensors_delay_and_noise() {
        let mut truth = PlantState {
            p: Vector3::zeros(),
            v: Vector3::zeros(),
            r: nalgebra::Matrix3::identity(),
            omega: Vector3::zeros(),
        };
        let params = SensorParams {
            latency: 0.02,
            ..SensorParams::default()
        };
        let mut s = Sensors::new(params, 0.0, &truth);
        for k in 1..=10 {
            truth.p.x = k as f64;
            s.sample(k as f64 * 0.01, &truth);
            assert_eq!(s.measured.p.x, (k as f64 - 2.0).max(0.0));
        }
        let noisy = SensorParams {
            noise_att: 0.01,
            ..SensorParams::default()
        };
        let mut s = Sensors::new(noisy, 0.0, &truth);
        s.sample(0.01, &truth);
        assert!(so3::orthonormality_error(&s.measured.r) < 1e-14);
        assert!(s.measured.r != truth.r);
    }
}
