//! The interface every HeliFMU plant shares with `HeliPlant.fmu`: the rows of
//! its parameters, inputs and outputs (names, value references, units,
//! starts), and where each of them lives in `heli`'s plant types. A plant FMU
//! adds its derivative rows and any extra variables; the controller connects
//! to any of them unchanged. No FMI symbols here, so every plant FMU can
//! depend on it.

use fmi2_layer::model::{ValueReference, Variable};
use fmi2_layer::units::short::{M, MPS, N, NM, NONE, RAD, RPS};
use heli::plant::{PlantInputs, PlantState};
use heli::PlantParams;
use nalgebra::Matrix3;

/// Value references of the velocity and rotation outputs (states in ME).
pub const V: [ValueReference; 3] = [203, 204, 205];
pub const R: [ValueReference; 9] = [206, 207, 208, 209, 210, 211, 212, 213, 214];
/// Value references from here on are inputs, outputs and derivatives.
pub const FIRST_INPUT_VR: ValueReference = 100;

/// HeliPlant's parameters, inputs and outputs, in table order.
#[rustfmt::skip]
pub const ROWS: [Variable; 62] = [
    Variable::parameter(0, "m", 8.2, Some("kg"), "mass m"),
    Variable::parameter(1, "J_x", 0.18, Some("kg.m2"), "roll moment of inertia J_x"),
    Variable::parameter(2, "J_y", 0.34, Some("kg.m2"), "pitch moment of inertia J_y"),
    Variable::parameter(3, "J_z", 0.28, Some("kg.m2"), "yaw moment of inertia J_z"),
    Variable::parameter(4, "g", 9.81, Some("m/s2"), "gravitational acceleration g"),
    Variable::parameter(5, "h_m", 0.235, M, "main-rotor hub above the c.g. h_m"),
    Variable::parameter(6, "l_m", 0.0, M, "main-rotor hub ahead of the c.g. l_m"),
    Variable::parameter(7, "h_t", 0.08, M, "tail rotor above the c.g. h_t"),
    Variable::parameter(8, "l_t", 0.91, M, "tail rotor behind the c.g. l_t"),
    Variable::parameter(9, "L_b", 54.0, Some("N.m/rad"), "hub torsional stiffness, roll, L_b"),
    Variable::parameter(10, "M_a", 54.0, Some("N.m/rad"), "hub torsional stiffness, pitch, M_a"),
    Variable::parameter(11, "C_m", 0.002785, NONE, "main-rotor torque coefficient C_m of (7) [N^-0.5 m]"),
    Variable::parameter(12, "D_m", 4.289, NM, "main-rotor profile torque D_m of (7)"),
    Variable::parameter(13, "C_t", 0.003563, NONE, "tail-rotor torque coefficient C_t of (7) [N^-0.5 m]"),
    Variable::parameter(14, "D_t", 0.03687, NM, "tail-rotor profile torque D_t of (7)"),
    Variable::parameter(15, "p0_x", 5.0, M, "initial position x, earth frame"),
    Variable::parameter(16, "p0_y", 5.0, M, "initial position y, earth frame"),
    Variable::parameter(17, "p0_z", 0.0, M, "initial position z (up), earth frame"),
    Variable::parameter(18, "v0_x", 0.0, MPS, "initial velocity x, earth frame"),
    Variable::parameter(19, "v0_y", 0.0, MPS, "initial velocity y, earth frame"),
    Variable::parameter(20, "v0_z", 0.0, MPS, "initial velocity z, earth frame"),
    Variable::parameter(21, "omega0_x", 0.0, RPS, "initial body rate x"),
    Variable::parameter(22, "omega0_y", 0.0, RPS, "initial body rate y"),
    Variable::parameter(23, "omega0_z", 0.0, RPS, "initial body rate z"),
    Variable::parameter(24, "phi0", 0.0, RAD, "initial roll (ZYX Euler)"),
    Variable::parameter(25, "theta0", 0.0, RAD, "initial pitch (ZYX Euler)"),
    Variable::parameter(26, "psi0", 0.0, RAD, "initial yaw (ZYX Euler)"),
    Variable::parameter(27, "mass_drop_time", 30.0, Some("s"), "time of the mass drop"),
    Variable::parameter(28, "mass_drop_fraction", 0.4, NONE, "fraction of m lost at mass_drop_time (0 disables) [1]"),
    Variable::parameter(29, "solver_step", 0.001, Some("s"), "largest RK4 substep inside doStep"),
    Variable::input(100, "T_m", 80.442, N, "main-rotor thrust T_m"),
    Variable::input(101, "T_t", 6.921, N, "tail-rotor thrust T_t"),
    Variable::input(102, "a_s", 0.0, RAD, "longitudinal flapping angle a_s"),
    Variable::input(103, "b_s", 0.0, RAD, "lateral flapping angle b_s"),
    Variable::input(104, "F_ext_x", 0.0, N, "external force x, earth frame"),
    Variable::input(105, "F_ext_y", 0.0, N, "external force y, earth frame"),
    Variable::input(106, "F_ext_z", 0.0, N, "external force z, earth frame"),
    Variable::input(107, "tau_ext_x", 0.0, NM, "external torque x, body frame"),
    Variable::input(108, "tau_ext_y", 0.0, NM, "external torque y, body frame"),
    Variable::input(109, "tau_ext_z", 0.0, NM, "external torque z, body frame"),
    Variable::output(200, "p_x", M, "position x, earth frame", &[200]),
    Variable::output(201, "p_y", M, "position y, earth frame", &[201]),
    Variable::output(202, "p_z", M, "position z (up), earth frame", &[202]),
    Variable::output(203, "v_x", MPS, "velocity x, earth frame", &[203]),
    Variable::output(204, "v_y", MPS, "velocity y, earth frame", &[204]),
    Variable::output(205, "v_z", MPS, "velocity z, earth frame", &[205]),
    Variable::output(206, "R_11", NONE, "rotation body to earth, row 1 column 1", &[206]),
    Variable::output(207, "R_12", NONE, "rotation body to earth, row 1 column 2", &[207]),
    Variable::output(208, "R_13", NONE, "rotation body to earth, row 1 column 3", &[208]),
    Variable::output(209, "R_21", NONE, "rotation body to earth, row 2 column 1", &[209]),
    Variable::output(210, "R_22", NONE, "rotation body to earth, row 2 column 2", &[210]),
    Variable::output(211, "R_23", NONE, "rotation body to earth, row 2 column 3", &[211]),
    Variable::output(212, "R_31", NONE, "rotation body to earth, row 3 column 1", &[212]),
    Variable::output(213, "R_32", NONE, "rotation body to earth, row 3 column 2", &[213]),
    Variable::output(214, "R_33", NONE, "rotation body to earth, row 3 column 3", &[214]),
    Variable::output(215, "omega_x", RPS, "body angular velocity x", &[215]),
    Variable::output(216, "omega_y", RPS, "body angular velocity y", &[216]),
    Variable::output(217, "omega_z", RPS, "body angular velocity z", &[217]),
    Variable::output(218, "phi", RAD, "roll angle (ZYX Euler), for plots", &R),
    Variable::output(219, "theta", RAD, "pitch angle (ZYX Euler), for plots", &R),
    Variable::output(220, "psi", RAD, "yaw angle (ZYX Euler), for plots", &R),
    Variable::output(221, "mass", Some("kg"), "current mass (after the mass drop m (1 - mass_drop_fraction))", &[]),
];

/// der(R) depends on R and ω (in every plant).
const DR_DEPS: [ValueReference; 12] = [206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216, 217];

/// The derivative rows 300–317 of the 18 states p, v, R, ω (their order is
/// the order of the continuous states). der(p) depends on v and der(R) on R
/// and ω; what der(v) and der(ω) depend on is the plant's.
#[rustfmt::skip]
pub const fn derivative_rows(
    dv_deps: &'static [ValueReference],
    dw_deps: &'static [ValueReference],
) -> [Variable; 18] {
    [
        Variable::derivative(300, "der(p_x)", 200, MPS, "derivative of p_x", &[V[0]]),
        Variable::derivative(301, "der(p_y)", 201, MPS, "derivative of p_y", &[V[1]]),
        Variable::derivative(302, "der(p_z)", 202, MPS, "derivative of p_z", &[V[2]]),
        Variable::derivative(303, "der(v_x)", 203, Some("m/s2"), "derivative of v_x", dv_deps),
        Variable::derivative(304, "der(v_y)", 204, Some("m/s2"), "derivative of v_y", dv_deps),
        Variable::derivative(305, "der(v_z)", 205, Some("m/s2"), "derivative of v_z", dv_deps),
        Variable::derivative(306, "der(R_11)", 206, Some("1/s"), "derivative of R_11", &DR_DEPS),
        Variable::derivative(307, "der(R_12)", 207, Some("1/s"), "derivative of R_12", &DR_DEPS),
        Variable::derivative(308, "der(R_13)", 208, Some("1/s"), "derivative of R_13", &DR_DEPS),
        Variable::derivative(309, "der(R_21)", 209, Some("1/s"), "derivative of R_21", &DR_DEPS),
        Variable::derivative(310, "der(R_22)", 210, Some("1/s"), "derivative of R_22", &DR_DEPS),
        Variable::derivative(311, "der(R_23)", 211, Some("1/s"), "derivative of R_23", &DR_DEPS),
        Variable::derivative(312, "der(R_31)", 212, Some("1/s"), "derivative of R_31", &DR_DEPS),
        Variable::derivative(313, "der(R_32)", 213, Some("1/s"), "derivative of R_32", &DR_DEPS),
        Variable::derivative(314, "der(R_33)", 214, Some("1/s"), "derivative of R_33", &DR_DEPS),
        Variable::derivative(315, "der(omega_x)", 215, Some("rad/s2"), "derivative of omega_x", dw_deps),
        Variable::derivative(316, "der(omega_y)", 216, Some("rad/s2"), "derivative of omega_y", dw_deps),
        Variable::derivative(317, "der(omega_z)", 217, Some("rad/s2"), "derivative of omega_z", dw_deps),
    ]
}

/// The parameter or input of the plant interface stored under `vr`.
/// Parameters (below `FIRST_INPUT_VR`) and inputs are two dense matches: one
/// match over both compiled to a chain of range tests for the inputs.
#[inline]
pub fn slot<'a>(
    params: &'a mut PlantParams,
    inputs: &'a mut PlantInputs,
    vr: ValueReference,
) -> Option<&'a mut f64> {
    if vr >= FIRST_INPUT_VR {
        input_slot(inputs, vr)
    } else {
        parameter_slot(params, vr)
    }
}

fn parameter_slot(params: &mut PlantParams, vr: ValueReference) -> Option<&mut f64> {
    let b = &mut params.body;
    let r = &mut params.rotor;
    Some(match vr {
        0 => &mut b.m,
        1..=3 => &mut b.j[(vr - 1) as usize],
        4 => &mut b.g,
        5 => &mut r.h_m,
        6 => &mut r.l_m,
        7 => &mut r.h_t,
        8 => &mut r.l_t,
        9 => &mut r.l_b,
        10 => &mut r.m_a,
        11 => &mut r.c_m,
        12 => &mut r.d_m,
        13 => &mut r.c_t,
        14 => &mut r.d_t,
        15..=17 => &mut params.p0[(vr - 15) as usize],
        18..=20 => &mut params.v0[(vr - 18) as usize],
        21..=23 => &mut params.omega0[(vr - 21) as usize],
        24..=26 => &mut params.euler0[(vr - 24) as usize],
        27 => &mut params.mass_drop_time,
        28 => &mut params.mass_drop_fraction,
        29 => &mut params.solver_step,
        _ => return None,
    })
}

#[inline]
fn input_slot(inputs: &mut PlantInputs, vr: ValueReference) -> Option<&mut f64> {
    // Exact values only: Rust lowers range patterns to a chain of
    // comparisons, exact ones to a jump table.
    Some(match vr {
        100 => &mut inputs.t_m,
        101 => &mut inputs.t_t,
        102 => &mut inputs.a_s,
        103 => &mut inputs.b_s,
        104 => &mut inputs.f_ext.x,
        105 => &mut inputs.f_ext.y,
        106 => &mut inputs.f_ext.z,
        107 => &mut inputs.tau_ext.x,
        108 => &mut inputs.tau_ext.y,
        109 => &mut inputs.tau_ext.z,
        _ => return None,
    })
}

/// φ, θ or ψ (`k` = 0, 1, 2) of `r`; out of line, so that [`output`] stays
/// small enough to inline into fmi2GetReal.
#[inline(never)]
fn euler_angle(r: &Matrix3<f64>, k: usize) -> f64 {
    heli::so3::euler_zyx_angle(r, k)
}

/// The output `vr` (200–221) of a plant whose (measured) state is `y` and
/// whose mass is `mass()`. A match on exact values is one jump table, each
/// arm one load (a range or a division by three would come first).
#[inline(always)]
pub fn output(y: &PlantState, mass: impl FnOnce() -> f64, vr: ValueReference) -> Option<f64> {
    let r = &y.r;
    Some(match vr {
        200 => y.p.x,
        201 => y.p.y,
        202 => y.p.z,
        203 => y.v.x,
        204 => y.v.y,
        205 => y.v.z,
        206 => r[(0, 0)],
        207 => r[(0, 1)],
        208 => r[(0, 2)],
        209 => r[(1, 0)],
        210 => r[(1, 1)],
        211 => r[(1, 2)],
        212 => r[(2, 0)],
        213 => r[(2, 1)],
        214 => r[(2, 2)],
        215 => y.omega.x,
        216 => y.omega.y,
        217 => y.omega.z,
        218 => euler_angle(r, 0),
        219 => euler_angle(r, 1),
        220 => euler_angle(r, 2),
        221 => mass(),
        _ => return None,
    })
}
