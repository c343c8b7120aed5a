//! The controller's exact derivatives through its C ABIs (FMI 2.0 and 3.0,
//! Model Exchange and Co-Simulation): every output and state derivative over
//! every input and state equals a central difference of the FMU's own
//! outputs at operating points that cover hover, the 10 s turn, saturated
//! tanh terms and R near the barrier; the ModelStructure's zeros and linear
//! kinds hold; the adjoint is the transposed Jacobian; a perturbed R is
//! answered with status OK.

use fmi_master::raw::{RawFmu, RawInstance, CS, ME, OK, WARNING};
use fmi_master::testkit::{self, Point};
use heli::controller::command_attitude;
use heli::so3::{exp, rotation_from_euler_zyx};
use heli::trajectory::paper_reference;
use heli::{Controller, ControllerParams, Measurement, Physics, Plant, PlantParams, RefPoint};
use heli_controller::{ControllerModel, STATES};
use nalgebra::Vector3;

fn fmus() -> [RawFmu; 2] {
    [
        RawFmu::linked2(fmi_master::linked_fns2!(heli_controller)),
        RawFmu::linked3(fmi_master::linked_fns3!(heli_controller)),
    ]
}

/// The inputs in row order: p, v, R row by row, ω, then p_ref, v_ref, a_ref.
fn input_values(meas: &Measurement, reference: &RefPoint) -> Vec<f64> {
    let mut u: Vec<f64> = meas.p.iter().chain(meas.v.iter()).copied().collect();
    u.extend((0..9).map(|k| meas.r[(k / 3, k % 3)]));
    u.extend(meas.omega.iter());
    for x in [reference.p, reference.v, reference.a] {
        u.extend(x.iter());
    }
    u
}

fn state_values(
    sigma_hat: [f64; 3],
    zeta_hat: [f64; 3],
    x1: Vector3<f64>,
    x2: [f64; 3],
) -> Vec<f64> {
    let mut x = sigma_hat.to_vec();
    x.extend(zeta_hat);
    x.extend(x1.iter());
    x.extend(x2);
    x
}

/// The closed loop in-process (heli's own law and plant, the FMU pair's
/// coupling) flown to `t`: the plant's measurement, the controller's states
/// and the paper's reference there.
fn paper_run_at(t: f64) -> (Measurement, Vec<f64>, RefPoint) {
    let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
    let mut ctl = Controller::new(ControllerParams::default(), 0.0).unwrap();
    let external = RefPoint::default();
    let h = 1e-3;
    let n = (t / h).round() as usize;
    for k in 0..n {
        let tk = k as f64 * h;
        let meas = heli::sim::measure(&plant);
        let out = ctl.evaluate(tk, &meas, &external).unwrap();
        ctl.do_step(tk, h, &meas, &external).unwrap();
        plant
            .do_step(tk, h, &heli::sim::plant_inputs(&out))
            .unwrap();
    }
    let s = ctl.state;
    let x = state_values(s.sigma_hat.into(), s.zeta_hat.into(), s.x1, s.x2.into());
    (heli::sim::measure(&plant), x, paper_reference(t, t >= 10.0))
}

/// The operating points, with the floor each check allows on entries that
/// are 0 (the central difference's own error there).
fn points(fmu: &RawFmu) -> Vec<(&'static str, Point, f64)> {
    let inputs = fmu.vrs("input");
    let point = |meas: &Measurement, reference: &RefPoint, states: Vec<f64>| Point {
        states,
        inputs: inputs
            .iter()
            .copied()
            .zip(input_values(meas, reference))
            .collect(),
    };
    let g = 9.81;
    // Hover: near the reference, a small tilt and rate, the filter near U.
    let hover_ref = RefPoint {
        p: Vector3::new(1.0, -2.0, 10.0),
        ..RefPoint::default()
    };
    let hover = Measurement {
        p: Vector3::new(1.03, -1.98, 10.02),
        v: Vector3::new(0.02, -0.01, 0.03),
        r: rotation_from_euler_zyx(0.01, -0.02, 0.3),
        omega: Vector3::new(0.01, 0.02, -0.01),
    };
    let hover_x = state_values(
        [0.1, -0.2, 0.05],
        [0.01, 0.02, -0.01],
        Vector3::new(0.02, -0.01, g),
        [0.01, 0.0, -0.02],
    );
    // The turn: the paper's run 0.1 s after the reference's velocity jump.
    let (turn, turn_x, turn_ref) = paper_run_at(10.1);
    // Saturated tanh: position and rate errors far beyond 22 ε of every
    // Tanh of (14), (15), (28).
    let far = Measurement {
        p: Vector3::new(31.0, -27.0, 45.0),
        v: Vector3::new(6.0, -7.0, 5.0),
        r: rotation_from_euler_zyx(0.2, 0.1, -0.4),
        omega: Vector3::new(3.0, -2.0, 4.0),
    };
    let far_x = state_values(
        [1.5, -1.9, 1.0],
        [0.3, -0.2, 0.1],
        Vector3::new(1.0, 0.5, g),
        [0.2, -0.3, 0.1],
    );
    // R near the barrier: rotated 2.9 rad from R_c(x₁), ‖e_R‖ = sin 1.45.
    let x1 = Vector3::new(0.8, -0.6, g);
    let r_c = command_attitude(&x1).unwrap();
    let near = Measurement {
        r: r_c * exp(&(Vector3::new(0.3, -0.5, 0.81).normalize() * 2.9)),
        ..hover
    };
    let near_x = state_values(
        [0.1, -0.2, 0.05],
        [0.01, 0.02, -0.01],
        x1,
        [0.05, 0.02, 0.0],
    );
    // Floors: the differences' round-off (1e-16 |y| / 1e-5, |y| ≤ 1e3) and
    // their truncation h²/6 |y'''|, which near the barrier grows as
    // (1 - ‖e_R‖²)⁻³ ≈ 4e5.
    vec![
        ("hover", point(&hover, &hover_ref, hover_x), 1e-7),
        ("the 10 s turn", point(&turn, &turn_ref, turn_x), 1e-7),
        (
            "saturated tanh",
            point(&far, &RefPoint::default(), far_x),
            1e-7,
        ),
        ("R near the barrier", point(&near, &hover_ref, near_x), 1e-5),
    ]
}

/// An instance of `fmu` following the external reference (reference 0),
/// initialised, in Continuous-Time Mode (Model Exchange) or Step Mode.
fn initialised(fmu: &RawFmu, ty: fmi_master::codes::InterfaceType) -> RawInstance<'_> {
    let inst = fmu.instantiate("jacobian", ty);
    assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
    assert_eq!(inst.set_integer(&[fmu.vr("reference")], &[0]), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    if ty == ME {
        assert_eq!(inst.enter_continuous_time_mode(), OK);
    }
    inst
}

#[test]
fn model_exchange_derivatives_equal_central_differences() {
    for fmu in fmus() {
        let inst = initialised(&fmu, ME);
        let mut knowns = STATES.to_vec();
        knowns.extend(fmu.vrs("input"));
        let mut jacobians = Vec::new();
        for (name, point, floor) in points(&fmu) {
            assert_eq!(
                inst.set_continuous_states(Some(&point.states), STATES.len()),
                OK
            );
            for &(vr, value) in &point.inputs {
                assert_eq!(inst.set_real(&[vr], &[value]), OK);
            }
            let (dd, worst) = testkit::assert_jacobian_matches::<ControllerModel>(
                &inst, &STATES, &knowns, floor, name,
            );
            eprintln!(
                "{:?} {name}: largest relative difference {worst:e}",
                fmu.version()
            );
            jacobians.push(dd);
        }
        testkit::assert_linear_kinds_hold::<ControllerModel>(&knowns, &jacobians);
        // The points are what they claim: at the third the Tanh of (14) is
        // saturated (no slope of U in p), at the fourth ‖e_R‖ > 0.99.
        let (p_x, u_x) = (fmu.vr("p_x"), fmu.vr("U_x"));
        let j = knowns.iter().position(|&k| k == p_x).unwrap();
        let i = testkit::unknowns::<ControllerModel>()
            .iter()
            .position(|&u| u == u_x)
            .unwrap();
        assert_eq!(jacobians[2][j][i], 0.0, "saturated");
        assert!(jacobians[0][j][i] < -0.1, "not saturated at hover");
        assert!(inst.real(fmu.vr("e_R_norm")).unwrap() > 0.99);
    }
}

/// A Co-Simulation controller flown to `t` with the paper's reference on
/// measurements of heli's own plant (the FMU pair's coupling at 1 ms).
fn flown_to(fmu: &RawFmu, t: f64) -> RawInstance<'_> {
    let inst = fmu.instantiate("flown", CS);
    assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    let inputs: Vec<u32> = fmu.vrs("input");
    let actuators = ["T_m", "T_t", "a_s", "b_s"].map(|n| fmu.vr(n));
    let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
    let set = |plant: &Plant| {
        let u = input_values(&heli::sim::measure(plant), &RefPoint::default());
        assert_eq!(inst.set_real(&inputs, &u), OK);
    };
    set(&plant);
    assert_eq!(inst.exit_initialization_mode(), OK);
    let h = 1e-3;
    for k in 0..(t / h).round() as usize {
        set(&plant);
        let mut y = [0.0; 4];
        assert_eq!(inst.get_real(&actuators, &mut y), OK);
        let u = heli::PlantInputs {
            t_m: y[0],
            t_t: y[1],
            a_s: y[2],
            b_s: y[3],
            ..heli::PlantInputs::default()
        };
        assert_eq!(inst.do_step(k as f64 * h, h), OK);
        plant.do_step(k as f64 * h, h, &u).unwrap();
    }
    set(&plant);
    inst
}

#[test]
fn co_simulation_derivatives_over_the_inputs_equal_central_differences() {
    for fmu in fmus() {
        for t in [0.5, 10.1] {
            let inst = flown_to(&fmu, t);
            let knowns = fmu.vrs("input");
            let what = format!("{:?} at {t} s", fmu.version());
            let (_, worst) = testkit::assert_jacobian_matches::<ControllerModel>(
                &inst,
                &[],
                &knowns,
                1e-7,
                &what,
            );
            eprintln!("{what}: largest relative difference {worst:e}");
        }
    }
}

/// The largest step of a master's difference quotient on R (1e-4) leaves
/// every status OK, with one note in logInputs when the master logs that
/// category; 2e-2 off SO(3) is a warning (once); above 0.1 an error.
#[test]
fn a_perturbed_measured_attitude_is_answered_with_ok() {
    for fmu in fmus() {
        let inst = flown_to(&fmu, 1.0);
        assert_eq!(
            inst.set_debug_logging(true, Some(&[Some(c"logInputs")])),
            OK
        );
        let r_12 = fmu.vr("R_12");
        let outputs = fmu.vrs("output");
        let mut y = vec![0.0; outputs.len()];
        let r = inst.real(r_12).unwrap();
        for h in [1.5e-8, 1e-6, 2e-5, 1e-4, -1e-4] {
            assert_eq!(inst.set_real(&[r_12], &[r + h]), OK);
            assert_eq!(inst.get_real(&outputs, &mut y), OK, "{:?}", inst.log.all());
        }
        let notes: Vec<_> = inst
            .log
            .all()
            .into_iter()
            .filter(|m| m.category == "logInputs")
            .collect();
        assert_eq!(notes.len(), 1, "one note a run: {notes:?}");
        assert_eq!(notes[0].status, OK);
        assert!(
            notes[0].text.contains("the law uses the nearest rotation"),
            "{}",
            notes[0].text
        );
        assert!(inst.log.warnings().is_empty(), "{:?}", inst.log.warnings());
        // A step stays OK too.
        assert_eq!(inst.do_step(1.0, 1e-3), OK);
        // Off by more than 1e-2: a warning, once a run.
        for h in [2e-2, 3e-2] {
            assert_eq!(inst.set_real(&[r_12], &[r + h]), OK);
            let expect = if h == 2e-2 { WARNING } else { OK };
            assert_eq!(inst.get_real(&outputs, &mut y), expect, "{h}");
        }
        assert_eq!(inst.log.warnings().len(), 1, "{:?}", inst.log.warnings());
        // Far off: refused.
        assert_eq!(inst.set_real(&[r_12], &[r + 0.2]), OK);
        assert_eq!(inst.get_real(&outputs, &mut y), fmi_master::raw::ERROR);
    }
}
