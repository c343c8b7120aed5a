//! Load the built FMUs through the `fmi` crate's FMI 2.0 importer and check
//! initialization, a few Co-Simulation steps and the Model Exchange entry
//! points.

mod support;

use fmi::fmi2::instance::{CoSimulation, Common, ModelExchange};
use support::importer::{controller as ctl, cs_in_initialization, import, plant};

const M: f64 = 8.2;
const G: f64 = 9.81;
const H: f64 = 1e-3;

#[test]
fn plant_cs_initializes_and_steps() {
    let imp = import("HeliPlant");
    let mut fmu = cs_in_initialization(&imp, "plant");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");

    let mut p = [0.0; 3];
    fmu.get_real(&plant::MEAS[..3], &mut p).expect("get p");
    assert_eq!(p, [5.0, 5.0, 0.0], "initial position");

    // hover inputs: thrust = weight, no tail thrust, no flapping
    fmu.set_real(&plant::INPUTS, &[M * G, 0.0, 0.0, 0.0])
        .expect("set inputs");
    for k in 0..100 {
        let t = k as f64 * H;
        let h = (k + 1) as f64 * H - t;
        fmu.do_step(t, h, true).expect("do_step");
    }
    let mut y = [0.0; 18];
    fmu.get_real(&plant::MEAS, &mut y).expect("get outputs");
    assert!(y.iter().all(|v| v.is_finite()), "outputs finite: {y:?}");
    let mut mass = [0.0];
    fmu.get_real(&[plant::MASS], &mut mass).expect("get mass");
    assert_eq!(mass[0], M, "mass output");
    assert_eq!(plant::P_X, plant::MEAS[0]);
    fmu.terminate().expect("terminate");
}

#[test]
fn controller_cs_hover_thrust_is_weight() {
    let imp = import("HeliController");
    let mut fmu = cs_in_initialization(&imp, "controller");
    // hover at the default p_hover = (0, 0, 10)
    fmu.set_integer(&[ctl::REFERENCE], &[2])
        .expect("set reference");
    let mut hover = [0.0; 3];
    fmu.get_real(&ctl::P_HOVER, &mut hover)
        .expect("get p_hover");
    assert_eq!(hover, [0.0, 0.0, 10.0], "default p_hover");
    let meas = ctl::at_rest_at_hover();
    fmu.set_real(&ctl::MEAS, &meas).expect("set inputs");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");

    let mut out = [0.0; 4];
    fmu.get_real(&ctl::OUTPUTS, &mut out).expect("get outputs");
    let weight = M * G;
    let rel = (out[0] - weight).abs() / weight;
    eprintln!(
        "controller hover: T_m = {:.17e}, m g = {weight:.17e}, rel diff {rel:.3e}; \
         T_t = {:e}, a_s = {:e}, b_s = {:e}",
        out[0], out[1], out[2], out[3]
    );
    assert!(rel <= 1e-9, "T_m = {} vs m g = {weight}", out[0]);
    assert!(out.iter().all(|v| v.is_finite()));

    for k in 0..100 {
        let t = k as f64 * H;
        let h = (k + 1) as f64 * H - t;
        fmu.do_step(t, h, true).expect("do_step");
    }
    fmu.get_real(&ctl::OUTPUTS, &mut out).expect("get outputs");
    assert!(out.iter().all(|v| v.is_finite()), "outputs finite: {out:?}");
    fmu.terminate().expect("terminate");
}

#[test]
fn plant_me_states_and_derivatives() {
    let imp = import("HeliPlant");
    let mut fmu = imp
        .instantiate_me("plant_me", false, false)
        .expect("instantiate_me");
    fmu.setup_experiment(None, 0.0, None)
        .expect("setup_experiment");
    fmu.enter_initialization_mode()
        .expect("enter_initialization_mode");
    fmu.set_real(&plant::INPUTS, &[M * G, 0.0, 0.0, 0.0])
        .expect("set inputs");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");

    let mut flags = fmi::EventFlags::default();
    fmu.new_discrete_states(&mut flags)
        .expect("new_discrete_states");
    fmu.enter_continuous_time_mode()
        .expect("enter_continuous_time_mode");
    fmu.set_time(0.0).expect("set_time");

    let mut x = [f64::NAN; plant::N_STATES];
    fmu.get_continuous_states(&mut x)
        .expect("get_continuous_states");
    assert_eq!(&x[..3], &[5.0, 5.0, 0.0], "first three states = p0");
    assert_eq!(&x[6..10], &[1.0, 0.0, 0.0, 0.0], "q of R(0) = I");
    assert!(x.iter().all(|v| v.is_finite()), "states finite: {x:?}");

    let mut dx = [f64::NAN; plant::N_STATES];
    fmu.get_derivatives(&mut dx).expect("get_derivatives");
    assert!(
        dx.iter().all(|v| v.is_finite()),
        "derivatives finite: {dx:?}"
    );
    // at rest: dp/dt = v = 0
    assert_eq!(&dx[..3], &[0.0, 0.0, 0.0]);
    fmu.terminate().expect("terminate");
}
