//! `HeliController.fmu` (modelIdentifier `heli_controller`): the adaptive
//! hierarchical tracking controller of Zou (2015), docs/model.md §4, as an
//! FMI 2.0 and FMI 3.0 Co-Simulation and Model Exchange FMU (one binary).
//! This crate is the variable table and the `Model` impl over
//! `heli::Controller`; the FMI layers do the rest.

use fmi_core::instance::time_eps;
use std::borrow::Cow;
use std::cell::RefCell;

use fmi_core::DependencyKind::{self, Constant, Fixed};
use fmi_core::{
    spread_seed, DefaultExperiment, InputSource, Model, ModelError, ModelInfo, ModelMessage,
    ValueReference, Variable,
};
use heli::controller::{
    signals, ControlOutput, ControllerState, ControllerVector, CONTROLLER_STATES,
};
use heli::sim::PAPER_SCENARIO as S;
use heli::{Controller, ControllerParams, Dual64, Measurement, Real, RefPoint, ReferenceKind};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Every input and internal state: what the outputs of the attitude loop
/// (direct feedthrough, through the filter's ẋ₂, the command attitude and
/// the thrust T_m of the allocation) depend on.
const ALL: &[&str] = &[
    "position",
    "velocity",
    "attitude",
    "rate",
    "reference",
    "sigma_hat",
    "zeta_hat",
    "filter_x1",
    "filter_x2",
];
/// T_m = m ‖U‖ (20): every component of U's knowns.
const THRUST: &[&str] = &["position", "velocity", "reference", "sigma_hat"];
/// U_i of (14), component by component: p_i, v_i, the reference's i
/// components and σ̂_i (a_ref enters with the factor 1 for reference 0).
const U_X: &[&str] = &["p_x", "v_x", "p_ref_x", "v_ref_x", "a_ref_x", "sigma_hat_x"];
const U_Y: &[&str] = &["p_y", "v_y", "p_ref_y", "v_ref_y", "a_ref_y", "sigma_hat_y"];
const U_Z: &[&str] = &["p_z", "v_z", "p_ref_z", "v_ref_z", "a_ref_z", "sigma_hat_z"];
/// e_R of (25): R and the command attitude R_c(x₁) of (21).
const ATTITUDE_ERROR: &[&str] = &["attitude", "filter_x1"];
/// ς̂̇_i of (29): ω̃_i through ω_i, R_e and ω_c(x₁, x₂), and ς̂_i.
const ZETA_HAT_X: &[&str] = &[
    "omega_x",
    "attitude",
    "filter_x1",
    "filter_x2",
    "zeta_hat_x",
];
const ZETA_HAT_Y: &[&str] = &[
    "omega_y",
    "attitude",
    "filter_x1",
    "filter_x2",
    "zeta_hat_y",
];
const ZETA_HAT_Z: &[&str] = &[
    "omega_z",
    "attitude",
    "filter_x1",
    "filter_x2",
    "zeta_hat_z",
];
/// σ̂̇_i of (15): ϑ_f,i (p_i, v_i and the reference's p, v) and σ̂_i (the
/// projection).
const SIGMA_HAT_X: &[&str] = &["p_x", "v_x", "p_ref_x", "v_ref_x", "sigma_hat_x"];
const SIGMA_HAT_Y: &[&str] = &["p_y", "v_y", "p_ref_y", "v_ref_y", "sigma_hat_y"];
const SIGMA_HAT_Z: &[&str] = &["p_z", "v_z", "p_ref_z", "v_ref_z", "sigma_hat_z"];
/// ẋ₂,i of the command filter: U_i's knowns and x₁,i, x₂,i.
const FILTER_X: &[&str] = &[
    "p_x",
    "v_x",
    "p_ref_x",
    "v_ref_x",
    "a_ref_x",
    "sigma_hat_x",
    "filter_x1_x",
    "filter_x2_x",
];
const FILTER_Y: &[&str] = &[
    "p_y",
    "v_y",
    "p_ref_y",
    "v_ref_y",
    "a_ref_y",
    "sigma_hat_y",
    "filter_x1_y",
    "filter_x2_y",
];
const FILTER_Z: &[&str] = &[
    "p_z",
    "v_z",
    "p_ref_z",
    "v_ref_z",
    "a_ref_z",
    "sigma_hat_z",
    "filter_x1_z",
    "filter_x2_z",
];
/// The filter's linear terms: −2ζω_n x₂ − ω_n² (x₁ − a_ref − …).
const FILTER_X_KINDS: &[(&str, DependencyKind)] = &[
    ("a_ref_x", Fixed),
    ("filter_x1_x", Fixed),
    ("filter_x2_x", Fixed),
];
const FILTER_Y_KINDS: &[(&str, DependencyKind)] = &[
    ("a_ref_y", Fixed),
    ("filter_x1_y", Fixed),
    ("filter_x2_y", Fixed),
];
const FILTER_Z_KINDS: &[(&str, DependencyKind)] = &[
    ("a_ref_z", Fixed),
    ("filter_x1_z", Fixed),
    ("filter_x2_z", Fixed),
];

fmi_core::variables! {
    /// Gains, the nominal model, the hover point, the solver step.
    pub mod parameters: parameter(p: ControllerParams) {
        0 "l_p" "s/m" "position-loop gain l_p of (14)" => p.gains.l_p;
        1 "k_p" "1/m" "position-loop gain k_p of (14)" => p.gains.k_p;
        2 "alpha_p" "m/s2" "position-loop gain alpha_p of (14)" => p.gains.alpha_p;
        3 "beta_p" "m/s2" "position-loop gain beta_p of (14)" => p.gains.beta_p;
        4 "k_R" "1/s" "attitude gain k_R of (27)" => p.gains.k_r;
        5 "k_omega" "N.m.s" "angular-rate gain k_omega of (28)" => p.gains.k_omega;
        6 "gamma_f" "" "adaptation gain gamma_f of (15)" => p.gains.gamma_f;
        7 "gamma_tau1" "" "adaptation gain gamma_tau1 of (29)" => p.gains.gamma_tau1;
        8 "gamma_tau2" "" "leakage gain gamma_tau2 of (29)" => p.gains.gamma_tau2;
        9 "eps_f" "1/s" "smoothing width epsilon_f of (14)-(15)" => p.gains.eps_f;
        10 "eps_tau" "rad/s" "smoothing width epsilon_tau of (28)-(29)" => p.gains.eps_tau;
        11 "kappa_f_x" "m/s2" "bound kappa_f of sigma_hat_x in (15)" => p.gains.kappa_f.x;
        12 "kappa_f_y" "m/s2" "bound kappa_f of sigma_hat_y in (15)" => p.gains.kappa_f.y;
        13 "kappa_f_z" "m/s2" "bound kappa_f of sigma_hat_z in (15)" => p.gains.kappa_f.z;
        14 "filter_omega" "rad/s" "command-filter natural frequency" => p.gains.filter_omega;
        15 "filter_zeta" "" "command-filter damping ratio" => p.gains.filter_zeta;
        20 "m" "kg" "nominal mass m used by (20)" => p.body.m;
        21 "J_x" "kg.m2" "nominal roll inertia J_x" => p.body.j.x;
        22 "J_y" "kg.m2" "nominal pitch inertia J_y" => p.body.j.y;
        23 "J_z" "kg.m2" "nominal yaw inertia J_z" => p.body.j.z;
        24 "g" "m/s2" "gravitational acceleration g" => p.body.g;
        25 "h_m" "m" "nominal main-rotor hub height above the c.g." => p.rotor.h_m;
        26 "l_m" "m" "nominal main-rotor hub offset ahead of the c.g." => p.rotor.l_m;
        27 "h_t" "m" "nominal tail-rotor height above the c.g." => p.rotor.h_t;
        28 "l_t" "m" "nominal tail-rotor arm behind the c.g." => p.rotor.l_t;
        29 "L_b" "N.m/rad" "nominal hub stiffness, roll" => p.rotor.l_b;
        30 "M_a" "N.m/rad" "nominal hub stiffness, pitch" => p.rotor.m_a;
        31 "C_m" "" "nominal main-rotor torque coefficient of (7) [N^-0.5 m]" => p.rotor.c_m;
        32 "D_m" "N.m" "nominal main-rotor profile torque of (7)" => p.rotor.d_m;
        33 "C_t" "" "nominal tail-rotor torque coefficient of (7) [N^-0.5 m]" => p.rotor.c_t;
        34 "D_t" "N.m" "nominal tail-rotor profile torque of (7)" => p.rotor.d_t;
        40 "p_hover_x" "m" "hover point x for reference = 2" => p.p_hover.x;
        41 "p_hover_y" "m" "hover point y for reference = 2" => p.p_hover.y;
        42 "p_hover_z" "m" "hover point z for reference = 2" => p.p_hover.z;
        43 "solver_step" "s" "largest RK4 substep of the internal states" => p.solver_step;
    }

    /// The reference trajectory's code (kept as given, checked by validate).
    pub mod reference: parameter(m: ControllerModel) {
        50 "reference" int(0, 2) "reference trajectory: 0 = external inputs p_ref/v_ref/a_ref, 1 = the paper's lift and figure-eight, 2 = hover at p_hover" => i32: m.reference;
    }

    /// The inputs: the measurement (p, v, R row by row, ω), then the
    /// external reference (p_ref, v_ref, a_ref).
    pub mod inputs: input(u: Inputs) {
        100 "p_x" "m" "measured position x, earth frame" in "position" bus "measurement" => u.meas.p.x;
        101 "p_y" "m" "measured position y, earth frame" in "position" bus "measurement" => u.meas.p.y;
        102 "p_z" "m" "measured position z (up), earth frame" in "position" bus "measurement" => u.meas.p.z;
        103 "v_x" "m/s" "measured velocity x, earth frame" in "velocity" bus "measurement" => u.meas.v.x;
        104 "v_y" "m/s" "measured velocity y, earth frame" in "velocity" bus "measurement" => u.meas.v.y;
        105 "v_z" "m/s" "measured velocity z, earth frame" in "velocity" bus "measurement" => u.meas.v.z;
        106 "R_11" "" "measured rotation body to earth, row 1 column 1" in "attitude" bus "measurement" => u.meas.r[(0, 0)];
        107 "R_12" "" "measured rotation body to earth, row 1 column 2" in "attitude" bus "measurement" => u.meas.r[(0, 1)];
        108 "R_13" "" "measured rotation body to earth, row 1 column 3" in "attitude" bus "measurement" => u.meas.r[(0, 2)];
        109 "R_21" "" "measured rotation body to earth, row 2 column 1" in "attitude" bus "measurement" => u.meas.r[(1, 0)];
        110 "R_22" "" "measured rotation body to earth, row 2 column 2" in "attitude" bus "measurement" => u.meas.r[(1, 1)];
        111 "R_23" "" "measured rotation body to earth, row 2 column 3" in "attitude" bus "measurement" => u.meas.r[(1, 2)];
        112 "R_31" "" "measured rotation body to earth, row 3 column 1" in "attitude" bus "measurement" => u.meas.r[(2, 0)];
        113 "R_32" "" "measured rotation body to earth, row 3 column 2" in "attitude" bus "measurement" => u.meas.r[(2, 1)];
        114 "R_33" "" "measured rotation body to earth, row 3 column 3" in "attitude" bus "measurement" => u.meas.r[(2, 2)];
        115 "omega_x" "rad/s" "measured body angular velocity x" in "rate" bus "measurement" => u.meas.omega.x;
        116 "omega_y" "rad/s" "measured body angular velocity y" in "rate" bus "measurement" => u.meas.omega.y;
        117 "omega_z" "rad/s" "measured body angular velocity z" in "rate" bus "measurement" => u.meas.omega.z;
        118 "p_ref_x" "m" "external reference position x (reference = 0)" in "reference" bus "reference" => u.external.p.x;
        119 "p_ref_y" "m" "external reference position y (reference = 0)" in "reference" bus "reference" => u.external.p.y;
        120 "p_ref_z" "m" "external reference position z (reference = 0)" in "reference" bus "reference" => u.external.p.z;
        121 "v_ref_x" "m/s" "external reference velocity x (reference = 0)" in "reference" bus "reference" => u.external.v.x;
        122 "v_ref_y" "m/s" "external reference velocity y (reference = 0)" in "reference" bus "reference" => u.external.v.y;
        123 "v_ref_z" "m/s" "external reference velocity z (reference = 0)" in "reference" bus "reference" => u.external.v.z;
        124 "a_ref_x" "m/s2" "external reference acceleration x (reference = 0)" in "reference" bus "reference" => u.external.a.x;
        125 "a_ref_y" "m/s2" "external reference acceleration y (reference = 0)" in "reference" bus "reference" => u.external.a.y;
        126 "a_ref_z" "m/s2" "external reference acceleration z (reference = 0)" in "reference" bus "reference" => u.external.a.z;
    }

    /// The law's outputs at the current time and inputs; σ̂ and ς̂ are
    /// continuous states.
    pub mod outputs: output<T: Real>(out: &ControlOutput<T>) {
        200 "T_m" "N" "main-rotor thrust command T_m = m ||U|| (20)" bus "actuators" deps(THRUST) => out.t_m;
        201 "T_t" "N" "tail-rotor thrust command from the allocation (38)" bus "actuators" deps(ALL) => out.t_t;
        202 "a_s" "rad" "longitudinal flapping command from the allocation (38)" bus "actuators" deps(ALL) => out.a_s;
        203 "b_s" "rad" "lateral flapping command from the allocation (38)" bus "actuators" deps(ALL) => out.b_s;
        204 "p_c_x" "m" "reference position in use x" deps(&["p_ref_x"]) kinds(&[("p_ref_x", Fixed)]) => out.reference.p.x;
        205 "p_c_y" "m" "reference position in use y" deps(&["p_ref_y"]) kinds(&[("p_ref_y", Fixed)]) => out.reference.p.y;
        206 "p_c_z" "m" "reference position in use z" deps(&["p_ref_z"]) kinds(&[("p_ref_z", Fixed)]) => out.reference.p.z;
        207 "p_e_x" "m" "position error p - p_c x" deps(&["p_x", "p_ref_x"]) kinds(&[("p_x", Constant), ("p_ref_x", Fixed)]) => out.p_e.x;
        208 "p_e_y" "m" "position error p - p_c y" deps(&["p_y", "p_ref_y"]) kinds(&[("p_y", Constant), ("p_ref_y", Fixed)]) => out.p_e.y;
        209 "p_e_z" "m" "position error p - p_c z" deps(&["p_z", "p_ref_z"]) kinds(&[("p_z", Constant), ("p_ref_z", Fixed)]) => out.p_e.z;
        210 "e_R_x" "" "attitude error e_R of (25), x" deps(ATTITUDE_ERROR) => out.e_r.x;
        211 "e_R_y" "" "attitude error e_R of (25), y" deps(ATTITUDE_ERROR) => out.e_r.y;
        212 "e_R_z" "" "attitude error e_R of (25), z" deps(ATTITUDE_ERROR) => out.e_r.z;
        213 "e_R_norm" "" "||e_R||, below 1 when no singularity" deps(ATTITUDE_ERROR) => signals::magnitude(&out.e_r);
        214 "sigma_hat_x" "m/s2" "adaptive bound estimate sigma_hat of (15), x" in "sigma_hat" init(&[]) => out.sigma_hat.x;
        215 "sigma_hat_y" "m/s2" "adaptive bound estimate sigma_hat of (15), y" in "sigma_hat" init(&[]) => out.sigma_hat.y;
        216 "sigma_hat_z" "m/s2" "adaptive bound estimate sigma_hat of (15), z" in "sigma_hat" init(&[]) => out.sigma_hat.z;
        217 "zeta_hat_x" "N.m" "adaptive bound estimate varsigma_hat of (29), x" in "zeta_hat" init(&[]) => out.zeta_hat.x;
        218 "zeta_hat_y" "N.m" "adaptive bound estimate varsigma_hat of (29), y" in "zeta_hat" init(&[]) => out.zeta_hat.y;
        219 "zeta_hat_z" "N.m" "adaptive bound estimate varsigma_hat of (29), z" in "zeta_hat" init(&[]) => out.zeta_hat.z;
        220 "U_x" "m/s2" "position-loop control U of (14), x" deps(U_X) kinds(&[("a_ref_x", Fixed)]) => out.u.x;
        221 "U_y" "m/s2" "position-loop control U of (14), y" deps(U_Y) kinds(&[("a_ref_y", Fixed)]) => out.u.y;
        222 "U_z" "m/s2" "position-loop control U of (14), z" deps(U_Z) kinds(&[("a_ref_z", Fixed)]) => out.u.z;
    }

    /// The command filter's states.
    pub mod filter: local(x: &ControllerState) {
        230 "filter_x1_x" "m/s2" "command filter state x1 (filtered U), x" in "filter_x1" => x.x1.x;
        231 "filter_x1_y" "m/s2" "command filter state x1 (filtered U), y" in "filter_x1" => x.x1.y;
        232 "filter_x1_z" "m/s2" "command filter state x1 (filtered U), z" in "filter_x1" => x.x1.z;
        233 "filter_x2_x" "m/s3" "command filter state x2 (filtered dU/dt), x" in "filter_x2" => x.x2.x;
        234 "filter_x2_y" "m/s3" "command filter state x2 (filtered dU/dt), y" in "filter_x2" => x.x2.y;
        235 "filter_x2_z" "m/s3" "command filter state x2 (filtered dU/dt), z" in "filter_x2" => x.x2.z;
    }

    /// der(x) of the 12 states σ̂, ς̂, x₁, x₂.
    pub mod derivatives: derivative<T: Real>(d: &ControllerState<T>) {
        300 der("sigma_hat_x") "m/s3" deps(SIGMA_HAT_X) => d.sigma_hat.x;
        301 der("sigma_hat_y") "m/s3" deps(SIGMA_HAT_Y) => d.sigma_hat.y;
        302 der("sigma_hat_z") "m/s3" deps(SIGMA_HAT_Z) => d.sigma_hat.z;
        303 der("zeta_hat_x") "N.m/s" deps(ZETA_HAT_X) kinds(&[("zeta_hat_x", Fixed)]) => d.zeta_hat.x;
        304 der("zeta_hat_y") "N.m/s" deps(ZETA_HAT_Y) kinds(&[("zeta_hat_y", Fixed)]) => d.zeta_hat.y;
        305 der("zeta_hat_z") "N.m/s" deps(ZETA_HAT_Z) kinds(&[("zeta_hat_z", Fixed)]) => d.zeta_hat.z;
        306 der("filter_x1_x") "m/s3" deps(&["filter_x2_x"]) kinds(&[("filter_x2_x", Constant)]) => d.x1.x;
        307 der("filter_x1_y") "m/s3" deps(&["filter_x2_y"]) kinds(&[("filter_x2_y", Constant)]) => d.x1.y;
        308 der("filter_x1_z") "m/s3" deps(&["filter_x2_z"]) kinds(&[("filter_x2_z", Constant)]) => d.x1.z;
        309 der("filter_x2_x") "m/s4" deps(FILTER_X) kinds(FILTER_X_KINDS) => d.x2.x;
        310 der("filter_x2_y") "m/s4" deps(FILTER_Y) kinds(FILTER_Y_KINDS) => d.x2.y;
        311 der("filter_x2_z") "m/s4" deps(FILTER_Z) kinds(FILTER_Z_KINDS) => d.x2.z;
    }
}

/// The table.
pub const VARIABLES: &[Variable] = &fmi_core::table![
    parameters::ROWS,
    reference::ROWS,
    inputs::ROWS,
    outputs::ROWS,
    filter::ROWS,
    derivatives::ROWS,
];
/// The rows agree with the bus contract (compile time).
const _: () = heli_bus::check(VARIABLES, heli_bus::Side::Controller);

/// Whether the rows are named `names`, in that order.
const fn named(rows: &[Variable], names: &[&str]) -> bool {
    if rows.len() != names.len() {
        return false;
    }
    let mut i = 0;
    while i < rows.len() {
        if !fmi_core::const_str::str_eq(rows[i].name, names[i]) {
            return false;
        }
        i += 1;
    }
    true
}
/// The inputs and outputs are the law's signals the firmware exchanges, in
/// their order (compile time).
const _: () = assert!(
    named(&inputs::ROWS, &signals::INPUT_NAMES),
    "the inputs are not heli's signals::INPUT_NAMES"
);
const _: () = assert!(
    named(&outputs::ROWS, &signals::OUTPUT_NAMES),
    "the outputs are not heli's signals::OUTPUT_NAMES"
);

/// The value references of the continuous states, in state order.
pub const STATES: [ValueReference; CONTROLLER_STATES] =
    fmi_core::table::state_value_references(VARIABLES);

/// The controller's inputs, each a field a row of `inputs` names.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inputs {
    /// What the plant's measurement bus carries.
    pub meas: Measurement,
    /// The external reference (followed when `reference` = 0).
    pub external: RefPoint,
}

/// The inputs as set, in row order (`inputs::index`): a set is one store.
type InputValues = [f64; inputs::COUNT];

/// The inputs a step has asked the master for at the last two times
/// (FMI 3.0 Intermediate Update Mode).
struct Asked {
    times: [f64; 2],
    values: [InputValues; 2],
    /// which of the two came last
    latest: usize,
}

/// The inputs `values` give.
fn inputs_of(values: &InputValues) -> Inputs {
    let mut u = Inputs::default();
    inputs::set_values(&mut u, values);
    u
}

/// The controller instance data: parameters, held inputs, the core controller
/// and the outputs computed at the current time (direct feedthrough, so they
/// are computed when first read after an input or the time changed).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ControllerModel {
    params: ControllerParams,
    reference: i32,
    inputs: InputValues,
    controller: Controller,
    time: f64,
    initialized: bool,
    #[serde(skip)]
    outputs: Option<ControlOutput>,
    /// The cached outputs are those of the start attitude in place of an
    /// unpropagated R (see `evaluate_unpropagated`): no first RK4 stage.
    #[serde(skip)]
    outputs_of_start_attitude: bool,
    /// The inputs' time derivatives of orders 1 and 2 at the current
    /// communication point (FMI 2.0 input derivatives), for the next step.
    input_rates: [InputValues; 2],
    /// Some input derivative is not zero: the next step extrapolates.
    extrapolating: bool,
    /// A first step (Co-Simulation) or the solver's first states (Model
    /// Exchange) has come: from now on the measurement is the plant's, and
    /// an R that is no rotation is an error.
    measuring: bool,
    /// A not yet propagated measurement has been reported (once a run).
    warned_unpropagated: bool,
    /// The law has projected a measured R off SO(3) by more than
    /// [`ROTATION_WARNING`] and the master has been told (once a run).
    warned_projection: bool,
    /// The law has projected a measured R off SO(3) by at most
    /// [`ROTATION_WARNING`] and said so in logInputs (once a run).
    noted_projection: bool,
    #[serde(skip)]
    message: Option<ModelMessage>,
}

/// A measured R off SO(3) by up to this max |RᵀR - I| is a rotation the law
/// takes silently (its nearest rotation; status OK, one line in the
/// category logInputs): the round-off of a double-precision rotation
/// (1e-16) and of one rounded to single precision (6e-8), and every
/// difference quotient a master takes on R's entries, whose steps of
/// √eps·|x| to 1e-4 (and 1e-3 with margin) move R off SO(3) by twice the
/// step (3e-8 to 2e-4, 2e-3). Beyond it the measurement itself is off (an
/// estimator that drifts, a frame mixed up): a warning, once a run, up to
/// the refusal at [`heli::controller::ROTATION_TOLERANCE`].
pub const ROTATION_WARNING: f64 = 1e-2;

/// Whether the law refused the measured R as no rotation.
fn is_not_a_rotation(e: &heli::HeliError) -> bool {
    matches!(
        e,
        heli::HeliError::NotARotation { .. } | heli::HeliError::NotProper { .. }
    )
}

/// The inputs over a step from their values and time derivatives at its
/// start: a second-order Taylor polynomial in each, except the measured R,
/// which moves on SO(3) at the body rate its derivatives give.
struct InputTaylor {
    inputs: InputValues,
    rates: [InputValues; 2],
    r: Matrix3<f64>,
    /// (Rᵀ Ṙ)^∨ and (Rᵀ R̈)^∨: the body rate ω and ω̇, as Rᵀ R̈ = (ω^×)² + ω̇^×
    /// with (ω^×)² symmetric.
    body_rate: [Vector3<f64>; 2],
}

impl InputTaylor {
    fn new(inputs: &InputValues, rates: &[InputValues; 2]) -> Self {
        let r = inputs_of(inputs).meas.r;
        let body_rate =
            rates.map(|rate| heli::so3::vee(&(r.transpose() * inputs_of(&rate).meas.r)));
        InputTaylor {
            inputs: *inputs,
            rates: *rates,
            r,
            body_rate,
        }
    }

    /// The measurement and external reference `s` after the step's start:
    /// u + u' s + u'' s²/2, and R exp((ω s + ω̇ s²/2)^×).
    fn at(&self, s: f64) -> (Measurement, RefPoint) {
        let half_s2 = 0.5 * s * s;
        let mut u = self.inputs;
        for ((x, d1), d2) in u.iter_mut().zip(&self.rates[0]).zip(&self.rates[1]) {
            *x += d1 * s + d2 * half_s2;
        }
        let mut u = inputs_of(&u);
        let [omega, omega_dot] = self.body_rate;
        u.meas.r = self.r * heli::so3::exp(&(omega * s + omega_dot * half_s2));
        (u.meas, u.external)
    }
}

impl ControllerModel {
    fn configured_params(&self) -> Result<ControllerParams, ModelError> {
        let mut p = self.params;
        p.reference = ReferenceKind::from_code(self.reference).map_err(ModelError::from_display)?;
        Ok(p)
    }

    /// Before initialisation the controller follows the parameters.
    #[inline(always)]
    fn sync_params(&mut self) -> Result<(), ModelError> {
        if !self.initialized {
            self.restart()?;
        }
        Ok(())
    }

    /// The state rate the cached outputs computed, as a step from this
    /// FMU's time takes it for its first RK4 stage
    /// ([`ControlOutput::first_stage`]); none for the start attitude's.
    #[inline(always)]
    fn first_stage(&self) -> Option<&ControllerState> {
        self.outputs
            .as_ref()
            .filter(|_| !self.outputs_of_start_attitude)
            .and_then(ControlOutput::first_stage)
    }

    /// The controller as a step from here runs it: itself once its filter
    /// is armed (after the first step), else an armed copy.
    fn stepping(&self, u: &Inputs) -> Cow<'_, Controller> {
        if self.controller.filter_armed {
            Cow::Borrowed(&self.controller)
        } else {
            Cow::Owned(self.controller.armed(self.time, &u.meas, &u.external))
        }
    }

    /// The controller anew from the parameters at this FMU's time (out of
    /// line: once a run).
    #[cold]
    #[inline(never)]
    fn restart(&mut self) -> Result<(), ModelError> {
        self.controller = Controller::new(self.configured_params()?, self.time)
            .map_err(ModelError::from_display)?;
        Ok(())
    }

    /// The outputs at the current time and inputs, computed on first use.
    fn outputs(&mut self) -> Result<&ControlOutput, ModelError> {
        if self.outputs.is_none() {
            self.sync_params()?;
            let Inputs { meas, external, .. } = inputs_of(&self.inputs);
            let mut law = self.controller.evaluate(self.time, &meas, &external);
            self.outputs_of_start_attitude = false;
            if !self.measuring && law.as_ref().is_err_and(is_not_a_rotation) {
                law = self.evaluate_unpropagated(&meas, &external);
                self.outputs_of_start_attitude = law.is_ok();
            }
            // Matched, not mapped: `map_err` would move the 46 numbers once more.
            match law {
                Ok(out) => {
                    if out.projected_defect > 0.0 {
                        self.note_projection(out.projected_defect);
                    }
                    self.outputs = Some(out)
                }
                Err(e) => return Err(ModelError::from_display(e)),
            }
        }
        Ok(self.outputs.as_ref().expect("just computed"))
    }

    /// The law before the first step on a measured R that is no rotation: a
    /// master that initialises the controller before the plant has not
    /// propagated the plant's outputs yet (zeros). The outputs that need R
    /// (T_t, a_s, b_s through the attitude loop, e_R) are those of the start
    /// attitude R = I, the level helicopter the inputs' starts describe;
    /// the rest (T_m, U, p_e, p_c, sigma_hat, zeta_hat) do not read R.
    #[cold]
    #[inline(never)]
    fn evaluate_unpropagated(
        &mut self,
        meas: &Measurement,
        external: &RefPoint,
    ) -> Result<ControlOutput, heli::HeliError> {
        let start = Measurement {
            r: Matrix3::identity(),
            ..*meas
        };
        let law = self.controller.evaluate(self.time, &start, external);
        if law.is_ok() && !self.warned_unpropagated {
            self.warned_unpropagated = true;
            self.message = Some(ModelMessage::Warning(format!(
                "the measured R is not a rotation (max |R^T R - I| = {:.3e}) before the first step: \
                 the plant's outputs have not reached the controller yet; T_t, a_s, b_s and e_R \
                 are those of the start attitude R = I until they do (from the first step on, \
                 such an R is an error; this warning is given once)",
                heli::so3::orthonormality_error(&meas.r)
            )));
        }
        law
    }

    /// Parameters, inputs, the filter states and the state derivatives.
    #[inline(never)]
    fn get_other_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        let value = parameters::get(&self.params, vr)
            .or_else(|| inputs::index(vr).map(|i| self.inputs[i]))
            .or_else(|| filter::get(&self.effective_state(), vr));
        match value {
            Some(v) => Ok(v),
            None => derivatives::get(&self.outputs()?.state_rate, vr)
                .ok_or_else(|| ModelError::unknown(Self::INFO.model_identifier, vr)),
        }
    }

    /// The law of `controller` at the current time, states and inputs, each
    /// moving along its rate: the time at `time_rate`, the internal states
    /// along `state_rate`, the inputs along `input_rate`.
    fn law_along(
        &self,
        controller: &Controller,
        time_rate: f64,
        state_rate: &ControllerState,
        input_rate: &InputValues,
    ) -> Result<ControlOutput<Dual64>, ModelError> {
        let u = inputs_of(&self.inputs);
        let du = inputs_of(input_rate);
        let x = controller.effective_state(self.time, &u.meas, &u.external);
        controller
            .evaluate_along(
                Dual64::new(self.time, time_rate),
                &x.along(state_rate),
                &u.meas.along(&du.meas),
                &u.external.along(&du.external),
            )
            .map_err(ModelError::from_display)
    }

    fn effective_state(&self) -> ControllerState {
        let u = inputs_of(&self.inputs);
        self.controller
            .effective_state(self.time, &u.meas, &u.external)
    }

    /// Say once a run that the law projected a measured R: a warning above
    /// [`ROTATION_WARNING`], a note in logInputs up to it.
    #[cold]
    fn note_projection(&mut self, defect: f64) {
        let tolerance = heli::controller::ROTATION_TOLERANCE;
        if defect > ROTATION_WARNING {
            if !self.warned_projection {
                self.warned_projection = true;
                self.message = Some(ModelMessage::Warning(format!(
                    "the measured R is off SO(3) by max |R^T R - I| = {defect:.3e} > {ROTATION_WARNING:e}: \
                     the law uses the nearest rotation (refused above {tolerance:e}; this warning is given once)"
                )));
            }
        } else if !self.noted_projection {
            self.noted_projection = true;
            self.message = Some(ModelMessage::Corrected(format!(
                "the measured R is off SO(3) by max |R^T R - I| = {defect:.3e} <= {ROTATION_WARNING:e}: \
                 the law uses the nearest rotation (a warning above {ROTATION_WARNING:e}, refused above \
                 {tolerance:e}; this note is given once)"
            )));
        }
    }

    /// Where a set of the parameter `vr` writes.
    #[inline(never)]
    fn parameter_slot(&mut self, vr: ValueReference) -> Result<&mut f64, ModelError> {
        parameters::slot(&mut self.params, vr)
            .ok_or_else(|| ModelError::unknown(Self::INFO.model_identifier, vr))
    }
}

impl Model for ControllerModel {
    const INFO: ModelInfo = ModelInfo {
        model_name: "HeliController",
        model_identifier: "heli_controller",
        description: "Adaptive hierarchical trajectory-tracking controller for a model-scaled helicopter \
                      (Zou, Nonlinear Dynamics 2015): position loop (14)-(15), command attitude (21), \
                      attitude loop (25)-(29), allocation (38)",
        author: "HeliFMU",
        version: env!("CARGO_PKG_VERSION"),
        variables: VARIABLES,
        default_experiment: DefaultExperiment::new(S.start_time, S.stop_time, S.step, S.tolerance),
        terminals: &heli_bus::CONTROLLER_TERMINALS,
    };
    const NUMBER_OF_STATES: usize = CONTROLLER_STATES;
    const MAX_INPUT_DERIVATIVE_ORDER: i32 = 2;
    const INTERMEDIATE_INPUTS: bool = true;
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;
    const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 1;

    fn new() -> Self {
        let params = ControllerParams::default();
        ControllerModel {
            params,
            reference: params.reference.code(),
            inputs: inputs::values(&Inputs::default()),
            controller: Controller::new(params, 0.0).expect("default parameters are valid"),
            time: 0.0,
            initialized: false,
            outputs: None,
            input_rates: [[0.0; inputs::COUNT]; 2],
            extrapolating: false,
            outputs_of_start_attitude: false,
            measuring: false,
            warned_unpropagated: false,
            warned_projection: false,
            noted_projection: false,
            message: None,
        }
    }

    // Inlined into the get loop: the outputs, read every step, are one jump
    // table on the cached law; the rest is out of line.
    #[inline(always)]
    fn get_real(&mut self, vr: ValueReference) -> Result<f64, ModelError> {
        if !outputs::contains(vr) {
            return self.get_other_real(vr);
        }
        if self.outputs.is_none() {
            self.outputs()?;
        }
        let out = self.outputs.as_ref().expect("just computed");
        Ok(outputs::get(out, vr).unwrap_or(f64::NAN))
    }

    // Inlined into the set loop: an input, set every step, is one store.
    #[inline(always)]
    fn set_real(&mut self, vr: ValueReference, value: f64) -> Result<(), ModelError> {
        match inputs::index(vr) {
            Some(i) => self.inputs[i] = value,
            None => *self.parameter_slot(vr)? = value,
        }
        self.outputs = None;
        Ok(())
    }

    fn validate(&self) -> Result<(), ModelError> {
        self.configured_params()?
            .validate()
            .map_err(ModelError::from_display)
    }

    fn get_integer(&mut self, vr: ValueReference) -> Result<i32, ModelError> {
        reference::get_integer(self, vr)
            .ok_or_else(|| ModelError::unknown(Self::INFO.model_identifier, vr))
    }

    fn set_integer(&mut self, vr: ValueReference, value: i32) -> Result<(), ModelError> {
        reference::set_integer(self, vr, value)
            .ok_or_else(|| ModelError::unknown(Self::INFO.model_identifier, vr))?;
        self.outputs = None;
        Ok(())
    }

    fn exit_initialization(&mut self, t0: f64) -> Result<(), ModelError> {
        self.time = t0;
        self.restart()?;
        self.initialized = true;
        self.outputs = None;
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), ModelError> {
        // The outputs read at t already hold the first RK4 stage. The master's
        // t is a k·h of its own, this FMU's time a sum of steps: they differ by
        // an ulp in a third of the steps at h = 1 ms, which must not cost a
        // second evaluation of the law (the layer has checked t against its
        // own time to `time_eps`; this FMU's time follows it).
        let rate_at_t = if (t - self.time).abs() <= time_eps(t) {
            self.first_stage().copied()
        } else {
            None
        };
        // A failed step leaves the controller as it was (the core's contract).
        let stepped = if self.extrapolating {
            let taylor = InputTaylor::new(&self.inputs, &self.input_rates);
            self.controller.do_step_varying(t, h, |s| taylor.at(s))
        } else {
            let u = inputs_of(&self.inputs);
            self.controller
                .do_step_from(t, h, &u.meas, &u.external, rate_at_t.as_ref())
        };
        // Input derivatives hold for one step: a master sets them anew.
        if self.extrapolating {
            self.input_rates = [[0.0; inputs::COUNT]; 2];
            self.extrapolating = false;
        }
        stepped.map_err(ModelError::from_display)?;
        self.time = t + h;
        self.outputs = None;
        self.measuring = true;
        Ok(())
    }

    fn do_step_intermediate(
        &mut self,
        t: f64,
        h: f64,
        source: &mut dyn InputSource,
    ) -> Result<(), ModelError> {
        // The master's inputs at the RK4 stage times after t (FMI 3.0
        // Intermediate Update Mode; the counterpart of FMI 2.0's input
        // derivatives, the master extrapolating). Asked once per time and in
        // increasing order: the stages of a substep share their middle, and
        // a substep starts where the last ended (the stepper asks for the
        // middle first), so the last two answers are kept.
        let asked = RefCell::new(Asked {
            times: [t; 2],
            values: [self.inputs; 2],
            latest: 0,
        });
        let source = RefCell::new(source);
        let stepped = self.controller.do_step_varying(t, h, |s| {
            let time = t + s;
            let mut asked = asked.borrow_mut();
            let near = |at: f64| (time - at).abs() <= time_eps(time);
            let (latest, previous) = (asked.latest, 1 - asked.latest);
            let slot = if near(asked.times[latest]) {
                latest
            } else if near(asked.times[previous]) {
                previous
            } else {
                // The previous answer gives way; the master's values are
                // set on the latest.
                asked.values[previous] = asked.values[latest];
                let values = &mut asked.values[previous];
                source.borrow_mut().inputs_at(time, &mut |vrs, given| {
                    for (&vr, &x) in vrs.iter().zip(given) {
                        if let Some(i) = inputs::index(vr) {
                            values[i] = x;
                        }
                    }
                });
                asked.times[previous] = time;
                asked.latest = previous;
                previous
            };
            let u = inputs_of(&asked.values[slot]);
            (u.meas, u.external)
        });
        stepped.map_err(ModelError::from_display)?;
        // The values set last remain the inputs (FMI 3.0).
        let asked = asked.into_inner();
        self.inputs = asked.values[asked.latest];
        self.time = t + h;
        self.outputs = None;
        self.measuring = true;
        Ok(())
    }

    fn set_time(&mut self, t: f64) {
        if t != self.time {
            self.time = t;
            self.outputs = None;
        }
    }

    fn get_continuous_states(&self, x: &mut [f64]) {
        x.copy_from_slice(self.effective_state().to_vector().as_slice());
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), ModelError> {
        // The master owns the states from here on: the filter is armed.
        self.controller.state =
            ControllerState::from_vector(&ControllerVector::from_column_slice(x));
        self.controller.filter_armed = true;
        self.outputs = None;
        self.measuring = true;
        Ok(())
    }

    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), ModelError> {
        let rate = self.outputs()?.state_rate;
        dx.copy_from_slice(rate.to_vector().as_slice());
        Ok(())
    }

    fn handle_events(&mut self, t: f64) {
        self.controller.handle_events(t);
        self.outputs = None;
    }

    fn next_time_event(&self) -> Option<f64> {
        self.controller.next_event()
    }

    fn set_input_derivative(
        &mut self,
        vr: ValueReference,
        order: i32,
        value: f64,
    ) -> Result<(), ModelError> {
        let Some(i) = inputs::index(vr) else {
            return Err(ModelError::unknown(Self::INFO.model_identifier, vr));
        };
        self.input_rates[order as usize - 1][i] = value;
        self.extrapolating |= value != 0.0;
        Ok(())
    }

    /// The outputs and state derivatives `unknowns` at the current time,
    /// states and inputs moving along `seed` over `knowns`: the law evaluated
    /// once in dual numbers (forward-mode automatic differentiation, exact).
    /// Along inputs only, with the filter as the law has it now (before the
    /// first step it sits on U, so U's inputs reach it); along a state, with
    /// the filter armed where it sits, as setting the states arms it.
    fn directional_derivative(
        &mut self,
        unknowns: &[ValueReference],
        knowns: &[ValueReference],
        seed: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.sync_params()?;
        let mut dx = ControllerVector::zeros();
        let mut du = [0.0; inputs::COUNT];
        spread_seed::<Self, _>(
            knowns,
            seed,
            &STATES,
            dx.as_mut_slice(),
            &mut du,
            |du, vr| inputs::index(vr).map(|i| &mut du[i]),
        )?;
        let along = ControllerState::from_vector(&dx);
        let law = if dx.iter().any(|&x| x != 0.0) {
            let stepping = self.stepping(&inputs_of(&self.inputs));
            self.law_along(&stepping, 0.0, &along, &du)?
        } else {
            self.law_along(&self.controller, 0.0, &along, &du)?
        };
        read_dual_parts(&law, unknowns, out)
    }

    /// The outputs' first time derivatives at the current communication
    /// point: the law's directional derivative along the states' own rate
    /// and time, with the filter as the step will run it (armed where it
    /// sits), plus, with input derivatives set for the coming step, the
    /// directional derivative over the inputs along them. The second is
    /// what a master adds itself where it cannot tell the inputs' rates
    /// (FMI 3.0), so both versions extrapolate alike.
    fn output_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        debug_assert!(orders.iter().all(|&k| k == 1));
        self.sync_params()?;
        let u = inputs_of(&self.inputs);
        let stepping = self.stepping(&u);
        // Once the filter is armed, the outputs read at this point hold the
        // rate, as for a step.
        let computed = self
            .controller
            .filter_armed
            .then(|| self.first_stage())
            .flatten();
        let rate = match computed {
            Some(rate) => *rate,
            None => stepping
                .state_rate(self.time, &stepping.state, &u.meas, &u.external)
                .map_err(ModelError::from_display)?,
        };
        let held = self.law_along(&stepping, 1.0, &rate, &[0.0; inputs::COUNT])?;
        read_dual_parts(&held, vrs, out)?;
        if self.extrapolating {
            let still = ControllerState::default();
            let inputs_moving =
                self.law_along(&self.controller, 0.0, &still, &self.input_rates[0])?;
            // A request may name an output more than once: no buffer sized
            // by the outputs' count.
            for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
                *o += dual_part(&inputs_moving, vr)?;
            }
        }
        Ok(())
    }

    #[inline(always)]
    fn take_message(&mut self) -> Option<ModelMessage> {
        self.message.take()
    }
}

/// The dual parts of the outputs and state derivatives `vrs` of `law`.
fn read_dual_parts(
    law: &ControlOutput<Dual64>,
    vrs: &[ValueReference],
    out: &mut [f64],
) -> Result<(), ModelError> {
    for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
        *o = dual_part(law, vr)?;
    }
    Ok(())
}

/// The dual part of the output or state derivative `vr` of `law`.
fn dual_part(law: &ControlOutput<Dual64>, vr: ValueReference) -> Result<f64, ModelError> {
    outputs::get(law, vr)
        .or_else(|| derivatives::get(&law.state_rate, vr))
        .map(|y| y.eps)
        .ok_or_else(|| ModelError::unknown(ControllerModel::INFO.model_identifier, vr))
}

fmi2::export_fmu!(ControllerModel);
fmi3::export_fmu!(ControllerModel);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_firmwares_signals_read_and_write_the_fields_these_rows_do() {
        // Each input a value of its own, so a field read from another slot shows.
        let values: InputValues = std::array::from_fn(|k| k as f64 + 1.0);
        let u = inputs_of(&values);
        assert_eq!(signals::measurement_of(&values), (u.meas, u.external));
        // Each output field of a law's answer a value of its own.
        let controller = Controller::new(ControllerParams::default(), 0.0).unwrap();
        let meas = Measurement::default();
        let mut out = controller
            .evaluate(0.0, &meas, &RefPoint::default())
            .unwrap();
        let mut next = 0.0;
        let mut fresh = || {
            next += 1.0;
            next
        };
        let mut fresh3 = || Vector3::new(fresh(), fresh(), fresh());
        (out.reference.p, out.p_e, out.e_r) = (fresh3(), fresh3(), fresh3());
        (out.sigma_hat, out.zeta_hat, out.u) = (fresh3(), fresh3(), fresh3());
        (out.t_m, out.t_t, out.a_s, out.b_s) = (-1.0, -2.0, -3.0, -4.0);
        let flat = signals::outputs_of(&out);
        for (k, row) in outputs::ROWS.iter().enumerate() {
            assert_eq!(
                outputs::get(&out, row.value_reference),
                Some(flat[k]),
                "{}",
                row.name
            );
        }
    }

    #[test]
    fn each_input_row_has_a_field_of_its_own_at_its_index() {
        for (k, row) in inputs::ROWS.iter().enumerate() {
            assert_eq!(inputs::index(row.value_reference), Some(k));
            let mut values = [0.0; inputs::COUNT];
            values[k] = 1.0;
            let u = inputs_of(&values);
            assert_eq!(inputs::values(&u), values);
            for other in &inputs::ROWS {
                let expect = if other == row { 1.0 } else { 0.0 };
                assert_eq!(
                    inputs::get(&u, other.value_reference),
                    Some(expect),
                    "{} after setting {}",
                    other.name,
                    row.name
                );
            }
        }
        let last = inputs::ROWS[inputs::COUNT - 1].value_reference;
        assert_eq!(inputs::index(inputs::ROWS[0].value_reference - 1), None);
        assert_eq!(inputs::index(last + 1), None);
        // R row by row, as its names say.
        let mut values = [0.0; inputs::COUNT];
        values[inputs::index(107).unwrap()] = 1.0;
        assert_eq!(inputs_of(&values).meas.r[(0, 1)], 1.0);
        // The starts are the law's own default measurement and reference.
        let u = inputs_of(&ControllerModel::new().inputs);
        assert_eq!(u.meas, Measurement::default());
        assert_eq!(u.external, RefPoint::default());
    }
}

#[cfg(test)]
mod initialisation_order {
    use super::*;

    /// The value references of the measured R (R_11 .. R_33).
    const R: std::ops::Range<ValueReference> = 106..115;
    const T_T: ValueReference = 201;
    const E_R_NORM: ValueReference = 213;
    const T_M: ValueReference = 200;

    fn unpropagated() -> ControllerModel {
        let mut m = ControllerModel::new();
        for vr in R {
            m.set_real(vr, 0.0).unwrap();
        }
        m
    }

    #[test]
    fn before_the_first_step_a_zero_r_gives_the_start_attitudes_outputs_and_one_warning() {
        let mut m = unpropagated();
        let t_t = m.get_real(T_T).expect("tolerated before the first step");
        let Some(ModelMessage::Warning(warning)) = m.take_message() else {
            panic!("a warning")
        };
        assert!(warning.contains("before the first step"), "{warning}");
        // The outputs are those of R = I (the inputs' starts), the rest untouched.
        let mut level = ControllerModel::new();
        assert_eq!(t_t, level.get_real(T_T).unwrap());
        assert_eq!(
            m.get_real(E_R_NORM).unwrap(),
            level.get_real(E_R_NORM).unwrap()
        );
        assert_eq!(m.get_real(T_M).unwrap(), level.get_real(T_M).unwrap());
        // Once a run.
        m.set_real(100, 0.5).unwrap();
        m.get_real(T_T).unwrap();
        assert!(m.take_message().is_none());
        m.exit_initialization(0.0).unwrap();
        assert!(m.get_real(T_T).is_ok());
    }

    #[test]
    fn from_the_first_step_on_a_zero_r_is_refused() {
        let mut m = unpropagated();
        m.exit_initialization(0.0).unwrap();
        m.get_real(T_T).unwrap();
        // The step itself refuses the measurement (no stage from R = I).
        let e = m.do_step(0.0, 1e-3).unwrap_err();
        assert!(e.to_string().contains("not a rotation"), "{e}");
        // A step on a real measurement, then zeros again: an error.
        let mut m = ControllerModel::new();
        m.exit_initialization(0.0).unwrap();
        m.do_step(0.0, 1e-3).unwrap();
        for vr in R {
            m.set_real(vr, 0.0).unwrap();
        }
        let e = m.get_real(T_T).unwrap_err();
        assert!(e.to_string().contains("not a rotation"), "{e}");
    }
}
