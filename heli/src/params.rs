//! Parameter sets with the defaults of docs/model.md §3–§4 (X-Cell 60,
//! Gavrilets 2003; gains of Section 4 of the paper).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::HeliError;
use crate::real::Real;

/// Rigid-body data: mass, inertia, gravity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RigidBody {
    /// m [kg]
    pub m: f64,
    /// diag(J_x, J_y, J_z) [kg m^2]
    pub j: Vector3<f64>,
    /// g [m/s^2]
    pub g: f64,
}

impl Default for RigidBody {
    fn default() -> Self {
        RigidBody {
            m: 8.2,
            j: Vector3::new(0.18, 0.34, 0.28),
            g: 9.81,
        }
    }
}

impl RigidBody {
    pub fn validate(&self) -> Result<(), HeliError> {
        positive("m", self.m)?;
        positive("J_x", self.j.x)?;
        positive("J_y", self.j.y)?;
        positive("J_z", self.j.z)?;
        finite("g", self.g)
    }
}

/// Rotor geometry and aerodynamics of the paper's Section 2.2 and (7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rotor {
    /// main-rotor hub above the c.g. [m]
    pub h_m: f64,
    /// main-rotor hub ahead of the c.g. [m]
    pub l_m: f64,
    /// tail rotor above the c.g. [m]
    pub h_t: f64,
    /// tail rotor behind the c.g. [m]
    pub l_t: f64,
    /// hub torsional stiffness, roll [N m/rad]
    pub l_b: f64,
    /// hub torsional stiffness, pitch [N m/rad]
    pub m_a: f64,
    /// main rotor C_m [N^-0.5 m] and D_m [N m] of (7)
    pub c_m: f64,
    pub d_m: f64,
    /// tail rotor C_t, D_t of (7)
    pub c_t: f64,
    pub d_t: f64,
}

impl Default for Rotor {
    fn default() -> Self {
        Rotor {
            h_m: 0.235,
            l_m: 0.0,
            h_t: 0.08,
            l_t: 0.91,
            l_b: 54.0,
            m_a: 54.0,
            c_m: 0.002785,
            d_m: 4.289,
            c_t: 0.003563,
            d_t: 0.03687,
        }
    }
}

impl Rotor {
    pub fn validate(&self) -> Result<(), HeliError> {
        for (name, v) in [
            ("h_m", self.h_m),
            ("l_m", self.l_m),
            ("h_t", self.h_t),
            ("l_t", self.l_t),
            ("L_b", self.l_b),
            ("M_a", self.m_a),
            ("C_m", self.c_m),
            ("D_m", self.d_m),
            ("C_t", self.c_t),
            ("D_t", self.d_t),
        ] {
            finite(name, v)?;
        }
        Ok(())
    }

    /// Main-rotor anti-torque τ_m = C_m |T_m|^1.5 + D_m (7).
    pub fn tau_m<T: Real>(&self, t_m: T) -> T {
        pow_1_5(t_m.abs()) * self.c_m + self.d_m
    }

    /// Tail-rotor anti-torque τ_t = C_t |T_t|^1.5 + D_t (7).
    pub fn tau_t<T: Real>(&self, t_t: T) -> T {
        pow_1_5(t_t.abs()) * self.c_t + self.d_t
    }
}

/// a^1.5 for a ≥ 0 as a √a: within 1 ulp like libm's pow, at a fifth of its
/// cost. At a = 0 it is 0 with the derivative 0 (a √a would give 0 · ∞).
#[inline]
fn pow_1_5<T: Real>(a: T) -> T {
    if a == T::zero() {
        T::zero()
    } else {
        a * a.sqrt()
    }
}

/// Everything the plant needs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub body: RigidBody,
    pub rotor: Rotor,
    /// initial position p(0) [m], earth frame
    pub p0: Vector3<f64>,
    /// initial velocity v(0) [m/s], earth frame
    pub v0: Vector3<f64>,
    /// initial body rate ω(0) [rad/s]
    pub omega0: Vector3<f64>,
    /// initial ZYX Euler angles (phi0, theta0, psi0) [rad]
    pub euler0: Vector3<f64>,
    /// time of the mass drop [s]
    pub mass_drop_time: f64,
    /// fraction of m lost at `mass_drop_time` (0 disables) [1]
    pub mass_drop_fraction: f64,
    /// largest RK4 substep [s]
    pub solver_step: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        PlantParams {
            body: RigidBody::default(),
            rotor: Rotor::default(),
            p0: Vector3::new(5.0, 5.0, 0.0),
            v0: Vector3::zeros(),
            omega0: Vector3::zeros(),
            euler0: Vector3::zeros(),
            mass_drop_time: 30.0,
            mass_drop_fraction: 0.4,
            solver_step: 0.001,
        }
    }
}

impl PlantParams {
    pub fn validate(&self) -> Result<(), HeliError> {
        self.body.validate()?;
        self.rotor.validate()?;
        for (name, v) in [
            ("p0", self.p0),
            ("v0", self.v0),
            ("omega0", self.omega0),
            ("euler0", self.euler0),
        ] {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(HeliError::invalid(name, f64::NAN, "must be finite"));
            }
        }
        finite("mass_drop_time", self.mass_drop_time)?;
        if !(0.0..1.0).contains(&self.mass_drop_fraction) {
            return Err(HeliError::invalid(
                "mass_drop_fraction",
                self.mass_drop_fraction,
                "must be in [0, 1)",
            ));
        }
        positive("solver_step", self.solver_step)
    }
}

/// Which reference p_c the controller tracks (the `reference` parameter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ReferenceKind {
    /// 0: p_c, ṗ_c, p̈_c from the controller's inputs.
    External,
    /// 1: the paper's lift then figure-eight (Section 4).
    PaperFigureEight,
    /// 2: hover at `p_hover`.
    Hover,
}

impl ReferenceKind {
    pub fn from_code(code: i32) -> Result<Self, HeliError> {
        match code {
            0 => Ok(ReferenceKind::External),
            1 => Ok(ReferenceKind::PaperFigureEight),
            2 => Ok(ReferenceKind::Hover),
            _ => Err(HeliError::invalid(
                "reference",
                code as f64,
                "must be 0 (external), 1 (paper) or 2 (hover)",
            )),
        }
    }

    pub fn code(self) -> i32 {
        match self {
            ReferenceKind::External => 0,
            ReferenceKind::PaperFigureEight => 1,
            ReferenceKind::Hover => 2,
        }
    }
}

/// Gains of (14), (15), (27)–(29) and the command filter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    pub l_p: f64,
    pub k_p: f64,
    pub alpha_p: f64,
    pub beta_p: f64,
    pub k_r: f64,
    pub k_omega: f64,
    pub gamma_f: f64,
    pub gamma_tau1: f64,
    pub gamma_tau2: f64,
    pub eps_f: f64,
    pub eps_tau: f64,
    /// κ_f, the bound of σ̂ in (15)
    pub kappa_f: Vector3<f64>,
    /// command filter natural frequency ω_n [rad/s]
    pub filter_omega: f64,
    /// command filter damping ζ [1]
    pub filter_zeta: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains {
            l_p: 0.5,
            k_p: 1.0,
            alpha_p: 1.0,
            beta_p: 4.0,
            k_r: 8.0,
            k_omega: 8.0,
            gamma_f: 0.02,
            gamma_tau1: 0.02,
            gamma_tau2: 2.5,
            eps_f: 0.02,
            eps_tau: 0.02,
            kappa_f: Vector3::new(2.0, 2.0, 2.0),
            filter_omega: 40.0,
            filter_zeta: 0.9,
        }
    }
}

impl Gains {
    pub fn validate(&self) -> Result<(), HeliError> {
        for (name, v) in [
            ("l_p", self.l_p),
            ("k_p", self.k_p),
            ("alpha_p", self.alpha_p),
            ("beta_p", self.beta_p),
            ("k_R", self.k_r),
            ("k_omega", self.k_omega),
            ("gamma_f", self.gamma_f),
            ("gamma_tau1", self.gamma_tau1),
            ("gamma_tau2", self.gamma_tau2),
            ("eps_f", self.eps_f),
            ("eps_tau", self.eps_tau),
            ("kappa_f_x", self.kappa_f.x),
            ("kappa_f_y", self.kappa_f.y),
            ("kappa_f_z", self.kappa_f.z),
            ("filter_omega", self.filter_omega),
            ("filter_zeta", self.filter_zeta),
        ] {
            positive(name, v)?;
        }
        Ok(())
    }
}

/// Everything the controller needs: gains, the nominal model, the reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    pub gains: Gains,
    /// nominal rigid body (the controller's m, J, g)
    pub body: RigidBody,
    /// nominal rotor data for the allocation (38)
    pub rotor: Rotor,
    pub reference: ReferenceKind,
    /// hover point for `ReferenceKind::Hover` [m]
    pub p_hover: Vector3<f64>,
    /// largest RK4 substep of the internal states [s]
    pub solver_step: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        ControllerParams {
            gains: Gains::default(),
            body: RigidBody::default(),
            rotor: Rotor::default(),
            reference: ReferenceKind::PaperFigureEight,
            p_hover: Vector3::new(0.0, 0.0, 10.0),
            solver_step: 0.001,
        }
    }
}

impl ControllerParams {
    pub fn validate(&self) -> Result<(), HeliError> {
        self.gains.validate()?;
        self.body.validate()?;
        self.rotor.validate()?;
        if !self.p_hover.iter().all(|x| x.is_finite()) {
            return Err(HeliError::invalid("p_hover", f64::NAN, "must be finite"));
        }
        positive("solver_step", self.solver_step)
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), HeliError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(HeliError::invalid(name, v, "must be finite and > 0"))
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), HeliError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(HeliError::invalid(name, v, "must be finite"))
    }
}

#[cfg(test)]
#[allow(clippy::field_reassign_with_default)]
mod tests {
    use super::*;

    #[test]
    fn hover_tail_thrust_matches_spec_start() {
        // docs/model.md §3, Inputs and outputs: T_m start 80.442 = m g, T_t
        // start 6.921 = τ_m / l_t at hover.
        let p = PlantParams::default();
        let t_m = p.body.m * p.body.g;
        assert!((t_m - 80.442).abs() < 1e-9);
        assert!((p.rotor.tau_m(t_m) / p.rotor.l_t - 6.921).abs() < 5e-4);
    }

    #[test]
    fn pow_1_5_is_within_one_ulp_of_pow() {
        let mut a = 1e-6;
        while a < 1e6 {
            let (fast, libm) = (pow_1_5(a), a.powf(1.5));
            let ulp = f64::from_bits(libm.to_bits() + 1) - libm;
            assert!((fast - libm).abs() <= ulp, "{a}: {fast} vs {libm}");
            a *= 1.0 + 1e-4;
        }
        assert_eq!(pow_1_5(0.0), 0.0);
        // |T|^1.5 has the derivative 1.5 √a, 0 at a = 0 (no 0 · ∞).
        let d = pow_1_5(crate::real::Dual64::new(4.0, 1.0));
        assert_eq!((d.re, d.eps), (8.0, 3.0));
        assert_eq!(pow_1_5(crate::real::Dual64::new(0.0, 1.0)).eps, 0.0);
        assert_eq!(pow_1_5(4.0), 8.0);
    }

    #[test]
    fn invalid_parameters_are_typed_errors() {
        let mut p = PlantParams::default();
        p.body.m = 0.0;
        assert!(matches!(
            p.validate(),
            Err(HeliError::InvalidParameter { name: "m", .. })
        ));
        let mut p = PlantParams::default();
        p.body.j.y = -1.0;
        assert!(matches!(
            p.validate(),
            Err(HeliError::InvalidParameter { name: "J_y", .. })
        ));
        let mut p = PlantParams::default();
        p.solver_step = 0.0;
        assert!(p.validate().is_err());
        assert!(ReferenceKind::from_code(7).is_err());
        assert!(ControllerParams::default().validate().is_ok());
    }
}
