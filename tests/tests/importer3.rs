//! Load the FMI 3.0 archives (`dist/fmi3/*.fmu`) through the `fmi` crate's
//! FMI 3.0 importer: each initialises and steps in Co-Simulation exactly as
//! its FMI 2.0 archive does through the FMI 2.0 importer, and enters
//! Continuous-Time Mode in Model Exchange with the states and derivatives
//! of the model description.

mod support;

use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet, ModelExchange};
use fmi::traits::FmiImport;
use support::importer::{controller as ctl, cs_in_initialization, import, import3, plant};

const M: f64 = 8.2;
const G: f64 = 9.81;
const H: f64 = 1e-3;
const STEPS: usize = 200;

/// The plant FMUs' inputs at hover and their outputs after `STEPS` steps,
/// through the FMI 3.0 importer.
fn plant_outputs_fmi3(name: &str) -> Vec<f64> {
    let imp = import3(name);
    let mut fmu = imp
        .instantiate_cs("plant", false, false, false, false, &[])
        .expect("instantiate_cs");
    fmu.enter_initialization_mode(None, 0.0, Some(60.0))
        .expect("enter_initialization_mode");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");
    fmu.set_float64(&plant::INPUTS, &[M * G, 0.0, 0.0, 0.0])
        .expect("set inputs");
    let (mut events, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
    for k in 0..STEPS {
        let t = k as f64 * H;
        let h = (k + 1) as f64 * H - t;
        fmu.do_step(
            t,
            h,
            true,
            &mut events,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .expect("do_step");
        assert!(!events && !terminate && !early, "{name}: step {k} flags");
        assert_eq!(last, t + h, "{name}: lastSuccessfulTime");
    }
    let mut y = vec![0.0; plant::MEAS.len()];
    fmu.get_float64(&plant::MEAS, &mut y).expect("get outputs");
    let mut time = [f64::NAN];
    fmu.get_float64(&[TIME], &mut time).expect("get time");
    assert_eq!(time[0], STEPS as f64 * H, "{name}: time after the steps");
    fmu.terminate().expect("terminate");
    y
}

/// The same run through the FMI 2.0 importer.
fn plant_outputs_fmi2(name: &str) -> Vec<f64> {
    let imp = import(name);
    let mut fmu = cs_in_initialization(&imp, "plant");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");
    fmu.set_real(&plant::INPUTS, &[M * G, 0.0, 0.0, 0.0])
        .expect("set inputs");
    for k in 0..STEPS {
        let t = k as f64 * H;
        fmu.do_step(t, (k + 1) as f64 * H - t, true)
            .expect("do_step");
    }
    let mut y = vec![0.0; plant::MEAS.len()];
    fmu.get_real(&plant::MEAS, &mut y).expect("get outputs");
    y
}

/// FMI 3.0's independent variable.
const TIME: u32 = 999_999;

#[test]
fn plants_step_in_co_simulation_as_their_fmi2_archives_do() {
    for name in ["HeliPlant", "HeliPlantHiFi"] {
        let (y3, y2) = (plant_outputs_fmi3(name), plant_outputs_fmi2(name));
        assert!(y3.iter().all(|v| v.is_finite()), "{name}: {y3:?}");
        let bits = |y: &[f64]| y.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&y3), bits(&y2), "{name}: FMI 3.0 vs FMI 2.0");
    }
}

#[test]
fn controller_hovers_and_steps_in_co_simulation() {
    let imp = import3("HeliController");
    let mut fmu = imp
        .instantiate_cs("controller", false, false, false, false, &[])
        .expect("instantiate_cs");
    fmu.enter_initialization_mode(None, 0.0, Some(60.0))
        .expect("enter_initialization_mode");
    // The Integer `reference` is an Int32 in FMI 3.0: 2 = hover.
    fmu.set_int32(&[ctl::REFERENCE], &[2])
        .expect("set reference");
    let meas = ctl::at_rest_at_hover();
    fmu.set_float64(&ctl::MEAS, &meas).expect("set inputs");
    fmu.exit_initialization_mode()
        .expect("exit_initialization_mode");
    let mut out = [0.0; 4];
    fmu.get_float64(&ctl::OUTPUTS, &mut out)
        .expect("get outputs");
    let weight = M * G;
    assert!((out[0] - weight).abs() <= 1e-9 * weight, "T_m = {}", out[0]);
    let (mut events, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..STEPS {
        let t = k as f64 * H;
        fmu.do_step(
            t,
            (k + 1) as f64 * H - t,
            true,
            &mut events,
            &mut terminate,
            &mut early,
            &mut last,
        )
        .expect("do_step");
    }
    fmu.get_float64(&ctl::OUTPUTS, &mut out)
        .expect("get outputs");
    assert!(out.iter().all(|v| v.is_finite()), "outputs finite: {out:?}");
    let mut reference = [0];
    fmu.get_int32(&[ctl::REFERENCE], &mut reference)
        .expect("get reference");
    assert_eq!(reference, [2]);
    fmu.terminate().expect("terminate");
}

#[test]
fn every_fmu_enters_continuous_time_mode_with_its_states() {
    for name in ["HeliController", "HeliPlant", "HeliPlantHiFi"] {
        let imp = import3(name);
        let n_states = imp
            .model_description()
            .model_structure
            .continuous_state_derivatives()
            .count();
        let mut fmu = imp
            .instantiate_me(name, false, false)
            .expect("instantiate_me");
        fmu.enter_initialization_mode(None, 0.0, None)
            .expect("enter_initialization_mode");
        fmu.exit_initialization_mode()
            .expect("exit_initialization_mode");
        let mut flags = fmi::EventFlags::default();
        fmu.update_discrete_states(&mut flags)
            .expect("update_discrete_states");
        assert!(!flags.discrete_states_need_update && !flags.terminate_simulation);
        fmu.enter_continuous_time_mode()
            .expect("enter_continuous_time_mode");
        assert_eq!(
            fmu.get_number_of_continuous_states()
                .expect("number of states"),
            n_states,
            "{name}"
        );
        let mut x = vec![f64::NAN; n_states];
        fmu.get_continuous_states(&mut x)
            .expect("get_continuous_states");
        assert!(x.iter().all(|v| v.is_finite()), "{name}: states {x:?}");
        let mut dx = vec![f64::NAN; n_states];
        fmu.get_continuous_state_derivatives(&mut dx)
            .expect("get_continuous_state_derivatives");
        assert!(
            dx.iter().all(|v| v.is_finite()),
            "{name}: derivatives {dx:?}"
        );
        fmu.set_time(1e-3).expect("set_time");
        fmu.set_continuous_states(&x)
            .expect("set_continuous_states");
        let (mut enter, mut terminate) = (true, true);
        fmu.completed_integrator_step(true, &mut enter, &mut terminate)
            .expect("completed_integrator_step");
        assert!(!enter && !terminate, "{name}");
        if name == "HeliPlant" {
            assert_eq!(&x[..3], &[5.0, 5.0, 0.0], "p0");
            assert_eq!(&x[6..10], &[1.0, 0.0, 0.0, 0.0], "q of R(0) = I");
        }
        fmu.terminate().expect("terminate");
    }
}
