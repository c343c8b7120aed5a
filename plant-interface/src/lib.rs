//! The interface every HeliFMU plant shares with `HeliPlant.fmu`: its
//! parameters, inputs, outputs and state derivatives, each declared once
//! with where it lives in `heli`'s plant types. A plant FMU adds its own
//! variables; the controller connects to any of them unchanged. No FMI
//! symbols here, so every plant FMU can depend on it. The plant FMUs'
//! `Model`, written once over a physics of `heli`, is [`PlantModel`].

use heli::plant::{PlantInputs, PlantState};
use heli::so3::Quaternion;
use heli::{PlantParams, Real};
use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};

mod model;

pub use model::{plant_info, Extras, NoExtras, PlantFmu, PlantModel};

#[doc(hidden)]
pub use fmi_core;
#[doc(hidden)]
pub use heli;

/// φ, θ or ψ (`k` = 0, 1, 2) of `r`; out of line, so that the output
/// look-up stays small enough to inline into the get loop.
#[inline(never)]
pub fn euler_angle<T: Real>(r: &Matrix3<T>, k: usize) -> T {
    heli::so3::euler_zyx_angle(r, k)
}

/// What the outputs' start values are made of (their InitialUnknowns
/// dependencies): no input reaches them. R = Rz(psi0) Ry(theta0) Rx(phi0)
/// entry by entry; phi = atan2(R_32, R_33) and psi = atan2(R_21, R_11)
/// read cos(theta0) too (its sign beyond |theta0| = pi/2), theta = asin(-R_31)
/// only theta0; q is R's quaternion.
const EULER0: &[&str] = &["phi0", "theta0", "psi0"];
const PHI_THETA: &[&str] = &["phi0", "theta0"];
const THETA_PSI: &[&str] = &["theta0", "psi0"];
/// mass = m, or m (1 - mass_drop_fraction) once the start time reaches
/// mass_drop_time (`heli::Plant::mass`).
const MASS: &[&str] = &["m", "mass_drop_time", "mass_drop_fraction"];

fmi_core::variables! {
    /// HeliPlant's parameters.
    pub mod parameters: parameter(p: PlantParams) {
        0 "m" "kg" "mass m" => p.body.m;
        1 "J_x" "kg.m2" "roll moment of inertia J_x" => p.body.j.x;
        2 "J_y" "kg.m2" "pitch moment of inertia J_y" => p.body.j.y;
        3 "J_z" "kg.m2" "yaw moment of inertia J_z" => p.body.j.z;
        4 "g" "m/s2" "gravitational acceleration g" => p.body.g;
        5 "h_m" "m" "main-rotor hub above the c.g. h_m" => p.rotor.h_m;
        6 "l_m" "m" "main-rotor hub ahead of the c.g. l_m" => p.rotor.l_m;
        7 "h_t" "m" "tail rotor above the c.g. h_t" => p.rotor.h_t;
        8 "l_t" "m" "tail rotor behind the c.g. l_t" => p.rotor.l_t;
        9 "L_b" "N.m/rad" "hub torsional stiffness, roll, L_b" => p.rotor.l_b;
        10 "M_a" "N.m/rad" "hub torsional stiffness, pitch, M_a" => p.rotor.m_a;
        11 "C_m" "" "main-rotor torque coefficient C_m of (7) [N^-0.5 m]" => p.rotor.c_m;
        12 "D_m" "N.m" "main-rotor profile torque D_m of (7)" => p.rotor.d_m;
        13 "C_t" "" "tail-rotor torque coefficient C_t of (7) [N^-0.5 m]" => p.rotor.c_t;
        14 "D_t" "N.m" "tail-rotor profile torque D_t of (7)" => p.rotor.d_t;
        15 "p0_x" "m" "initial position x, earth frame" => p.p0.x;
        16 "p0_y" "m" "initial position y, earth frame" => p.p0.y;
        17 "p0_z" "m" "initial position z (up), earth frame" => p.p0.z;
        18 "v0_x" "m/s" "initial velocity x, earth frame" => p.v0.x;
        19 "v0_y" "m/s" "initial velocity y, earth frame" => p.v0.y;
        20 "v0_z" "m/s" "initial velocity z, earth frame" => p.v0.z;
        21 "omega0_x" "rad/s" "initial body rate x" => p.omega0.x;
        22 "omega0_y" "rad/s" "initial body rate y" => p.omega0.y;
        23 "omega0_z" "rad/s" "initial body rate z" => p.omega0.z;
        24 "phi0" "rad" "initial roll (ZYX Euler)" => p.euler0.x;
        25 "theta0" "rad" "initial pitch (ZYX Euler)" => p.euler0.y;
        26 "psi0" "rad" "initial yaw (ZYX Euler)" => p.euler0.z;
        27 "mass_drop_time" "s" "time of the mass drop" => p.mass_drop_time;
        28 "mass_drop_fraction" "" "fraction of m lost at mass_drop_time (0 disables) [1]" => p.mass_drop_fraction;
        29 "solver_step" "s" "largest RK4 substep inside doStep" => p.solver_step;
    }

    /// HeliPlant's inputs: rotor commands, external force and torque.
    pub mod inputs: input(u: PlantInputs) {
        100 "T_m" "N" "main-rotor thrust T_m" in "rotor" bus "actuators" => u.t_m;
        101 "T_t" "N" "tail-rotor thrust T_t" in "rotor" bus "actuators" => u.t_t;
        102 "a_s" "rad" "longitudinal flapping angle a_s" in "rotor" bus "actuators" => u.a_s;
        103 "b_s" "rad" "lateral flapping angle b_s" in "rotor" bus "actuators" => u.b_s;
        104 "F_ext_x" "N" "external force x, earth frame" in "force" => u.f_ext.x;
        105 "F_ext_y" "N" "external force y, earth frame" in "force" => u.f_ext.y;
        106 "F_ext_z" "N" "external force z, earth frame" in "force" => u.f_ext.z;
        107 "tau_ext_x" "N.m" "external torque x, body frame" in "torque" => u.tau_ext.x;
        108 "tau_ext_y" "N.m" "external torque y, body frame" in "torque" => u.tau_ext.y;
        109 "tau_ext_z" "N.m" "external torque z, body frame" in "torque" => u.tau_ext.z;
    }

    /// HeliPlant's outputs of the (measured) state `y` and the mass: p, v
    /// and ω are continuous states, R is computed from the attitude
    /// quaternion q (a state, see `attitude`). Over `f64`, or a dual number
    /// for their derivatives.
    pub mod outputs: output<T: Real>(y: &PlantState<T>, mass: impl FnOnce() -> T) {
        200 "p_x" "m" "position x, earth frame" in "p" bus "measurement" init(&["p0_x"]) => y.p.x;
        201 "p_y" "m" "position y, earth frame" in "p" bus "measurement" init(&["p0_y"]) => y.p.y;
        202 "p_z" "m" "position z (up), earth frame" in "p" bus "measurement" init(&["p0_z"]) => y.p.z;
        203 "v_x" "m/s" "velocity x, earth frame" in "v" bus "measurement" init(&["v0_x"]) => y.v.x;
        204 "v_y" "m/s" "velocity y, earth frame" in "v" bus "measurement" init(&["v0_y"]) => y.v.y;
        205 "v_z" "m/s" "velocity z, earth frame" in "v" bus "measurement" init(&["v0_z"]) => y.v.z;
        206 "R_11" "" "rotation body to earth, row 1 column 1" bus "measurement" deps(&["q"]) init(THETA_PSI) => y.r[(0, 0)];
        207 "R_12" "" "rotation body to earth, row 1 column 2" bus "measurement" deps(&["q"]) init(EULER0) => y.r[(0, 1)];
        208 "R_13" "" "rotation body to earth, row 1 column 3" bus "measurement" deps(&["q"]) init(EULER0) => y.r[(0, 2)];
        209 "R_21" "" "rotation body to earth, row 2 column 1" bus "measurement" deps(&["q"]) init(THETA_PSI) => y.r[(1, 0)];
        210 "R_22" "" "rotation body to earth, row 2 column 2" bus "measurement" deps(&["q"]) init(EULER0) => y.r[(1, 1)];
        211 "R_23" "" "rotation body to earth, row 2 column 3" bus "measurement" deps(&["q"]) init(EULER0) => y.r[(1, 2)];
        212 "R_31" "" "rotation body to earth, row 3 column 1" bus "measurement" deps(&["q"]) init(&["theta0"]) => y.r[(2, 0)];
        213 "R_32" "" "rotation body to earth, row 3 column 2" bus "measurement" deps(&["q"]) init(PHI_THETA) => y.r[(2, 1)];
        214 "R_33" "" "rotation body to earth, row 3 column 3" bus "measurement" deps(&["q"]) init(PHI_THETA) => y.r[(2, 2)];
        215 "omega_x" "rad/s" "body angular velocity x" in "omega" bus "measurement" init(&["omega0_x"]) => y.omega.x;
        216 "omega_y" "rad/s" "body angular velocity y" in "omega" bus "measurement" init(&["omega0_y"]) => y.omega.y;
        217 "omega_z" "rad/s" "body angular velocity z" in "omega" bus "measurement" init(&["omega0_z"]) => y.omega.z;
        218 "phi" "rad" "roll angle (ZYX Euler), for plots" deps(&["q"]) init(PHI_THETA) => euler_angle(&y.r, 0);
        219 "theta" "rad" "pitch angle (ZYX Euler), for plots" deps(&["q"]) init(&["theta0"]) => euler_angle(&y.r, 1);
        220 "psi" "rad" "yaw angle (ZYX Euler), for plots" deps(&["q"]) init(THETA_PSI) => euler_angle(&y.r, 2);
        221 "mass" "kg" "current mass (after the mass drop m (1 - mass_drop_fraction))" deps(&[]) init(MASS) => mass();
    }

    /// The attitude as the quaternion q (w, x, y, z) that Model Exchange
    /// integrates: R = R(q/|q|) is a rotation whatever a solver does to q.
    pub mod attitude: local(q: &Quaternion) {
        240 "q_w" "" "attitude quaternion w (state; R = R(q/|q|))" in "q" init(EULER0) => q[0];
        241 "q_x" "" "attitude quaternion x (state; R = R(q/|q|))" in "q" init(EULER0) => q[1];
        242 "q_y" "" "attitude quaternion y (state; R = R(q/|q|))" in "q" init(EULER0) => q[2];
        243 "q_z" "" "attitude quaternion z (state; R = R(q/|q|))" in "q" init(EULER0) => q[3];
    }
}

/// A plant FMU's variable table: the plant interface's rows (parameters,
/// inputs, outputs, the attitude quaternion), then the plant's own, its
/// state derivatives first: `plant_interface::table![derivatives::ROWS, ...]`.
#[macro_export]
macro_rules! table {
    ($($own:expr),+ $(,)?) => {
        $crate::fmi_core::table![
            $crate::parameters::ROWS,
            $crate::inputs::ROWS,
            $crate::outputs::ROWS,
            $crate::attitude::ROWS,
            $($own),+
        ]
    };
}

/// How many rows [`table!`] puts before the plant's own.
pub const INTERFACE_ROWS: usize =
    parameters::ROWS.len() + inputs::ROWS.len() + outputs::ROWS.len() + attitude::ROWS.len();

/// The derivative rows of the states p, v, q, ω, in state order (the
/// coordinates of `heli::plant::PLANT_COORDINATES`), as a module
/// `derivatives` of the plant crate. der(p)
/// depends on v and der(q) on q and ω in every plant; what der(v) and der(ω)
/// depend on is the plant's own: `v` and `omega` name it.
#[macro_export]
macro_rules! state_derivatives {
    (v: $dv:expr, omega: $dw:expr $(,)?) => {
        $crate::fmi_core::variables! {
            /// der(x) of the 13 states p, v, q, ω.
            pub mod derivatives: derivative<T: $crate::heli::Real>(d: &$crate::heli::plant::PlantCoordinates<T>) {
                300 der("p_x") "m/s" deps(&["v_x"]) => d[0];
                301 der("p_y") "m/s" deps(&["v_y"]) => d[1];
                302 der("p_z") "m/s" deps(&["v_z"]) => d[2];
                303 der("v_x") "m/s2" deps($dv) => d[3];
                304 der("v_y") "m/s2" deps($dv) => d[4];
                305 der("v_z") "m/s2" deps($dv) => d[5];
                306 der("q_w") "1/s" deps(&["q", "omega"]) => d[6];
                307 der("q_x") "1/s" deps(&["q", "omega"]) => d[7];
                308 der("q_y") "1/s" deps(&["q", "omega"]) => d[8];
                309 der("q_z") "1/s" deps(&["q", "omega"]) => d[9];
                315 der("omega_x") "rad/s2" deps($dw) => d[10];
                316 der("omega_y") "rad/s2" deps($dw) => d[11];
                317 der("omega_z") "rad/s2" deps($dw) => d[12];
            }
        }
    };
}

/// The attitude quaternion of a plant's continuous states: a Model Exchange
/// solver's own numbers (not normalised) once it set them, else the
/// quaternion of the plant's R (Co-Simulation, initialisation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Attitude(Option<Quaternion>);

impl Attitude {
    /// The quaternion, given the plant's R.
    #[inline]
    pub fn quaternion(&self, r: &Matrix3<f64>) -> Quaternion {
        self.0
            .unwrap_or_else(|| heli::so3::quaternion_of_rotation(r))
    }

    /// R is the plant's own again (a step, a new plant).
    #[inline(always)]
    pub fn follow_r(&mut self) {
        self.0 = None;
    }

    /// The solver set `q`; refused if it is no rotation (zero).
    pub fn set(&mut self, q: Quaternion) -> Result<(), fmi_core::ModelError> {
        if q.norm_squared() == 0.0 {
            return Err(fmi_core::ModelError::Computation(
                "the attitude quaternion q is zero: no rotation".into(),
            ));
        }
        self.0 = Some(q);
        Ok(())
    }
}

/// Set the parameter or input of the plant interface under `vr` to `value`:
/// an input (set every step) inline, a parameter out of line; false if `vr`
/// is neither.
#[inline(always)]
pub fn set(
    params: &mut PlantParams,
    inputs: &mut PlantInputs,
    vr: fmi_core::ValueReference,
    value: f64,
) -> bool {
    inputs::set(inputs, vr, value) || set_parameter(params, vr, value)
}

#[inline(never)]
fn set_parameter(params: &mut PlantParams, vr: fmi_core::ValueReference, value: f64) -> bool {
    parameters::set(params, vr, value)
}
