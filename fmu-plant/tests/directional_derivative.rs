//! fmi2GetDirectionalDerivative of HeliPlant: every state derivative and
//! output over every state and input equals a central difference of the
//! FMU's own derivatives and outputs, at hover and at 20 random points; bad
//! requests are errors with a message.

use fmi_master::raw::{RawFmu, RawInstance, Status, CS, ERROR, ME, OK};
use fmi_master::testkit::{self, Point};
use heli::hifi::Rng;
use heli_plant::{PlantModel, STATES};

fn fmu() -> RawFmu {
    RawFmu::linked2(fmi_master::linked_fns2!(heli_plant))
}

/// Hover at the input starts, then 20 random states (any attitude, |q| off
/// 1) and inputs.
fn points(fmu: &RawFmu) -> Vec<Point> {
    let hover = Point {
        states: vec![
            5.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ],
        inputs: vec![],
    };
    let mut rng = Rng::new(17, 0);
    let inputs = fmu.vrs("input");
    let ranges = [
        (60.0, 100.0),
        (4.0, 10.0),
        (-0.2, 0.2),
        (-0.2, 0.2),
        (-5.0, 5.0),
        (-5.0, 5.0),
        (-5.0, 5.0),
        (-0.5, 0.5),
        (-0.5, 0.5),
        (-0.5, 0.5),
    ];
    let random = (0..20).map(|_| {
        let mut states: Vec<f64> = (0..13).map(|_| rng.uniform_in(-3.0, 3.0)).collect();
        for q in &mut states[6..10] {
            *q = rng.uniform_in(-1.0, 1.0);
        }
        Point {
            states,
            inputs: inputs
                .iter()
                .zip(ranges)
                .map(|(&vr, (lo, hi))| (vr, rng.uniform_in(lo, hi)))
                .collect(),
        }
    });
    std::iter::once(hover).chain(random).collect()
}

/// FMI 2.0 and 3.0 (which checks the adjoint too).
#[test]
fn directional_derivatives_equal_central_differences() {
    let fmi3 = RawFmu::linked3(fmi_master::linked_fns3!(heli_plant));
    for fmu in [fmu(), fmi3] {
        let worst = testkit::assert_directional_derivatives_match::<PlantModel>(
            &fmu,
            &STATES,
            &points(&fmu),
            1e-8, // the differences' round-off
        );
        eprintln!("{:?}: largest relative difference {worst:e}", fmu.version());
    }
}

#[test]
fn the_states_are_p_v_q_omega() {
    let fmu = fmu();
    let names = [
        "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "q_w", "q_x", "q_y", "q_z",
    ];
    let mut expected: Vec<u32> = names.iter().map(|n| fmu.vr(n)).collect();
    expected.extend(["omega_x", "omega_y", "omega_z"].map(|n| fmu.vr(n)));
    assert_eq!(STATES.to_vec(), expected);
}

/// One directional derivative of `unknown` over `known`: its status and the
/// error messages it logged.
fn request(inst: &RawInstance, unknown: u32, known: u32, seed: f64) -> (Status, String) {
    inst.log.clear();
    let mut out = [0.0];
    let status = inst.get_directional_derivative(
        Some(&[unknown]),
        1,
        Some(&[known]),
        1,
        Some(&[seed]),
        Some(&mut out),
    );
    (status, inst.log.errors().join("; "))
}

#[test]
fn bad_requests_are_errors_with_a_message() {
    let fmu = fmu();
    let (der_v_x, t_m, p_x) = (fmu.vr("der(v_x)"), fmu.vr("T_m"), fmu.vr("p_x"));
    let me = fmu.instantiate("bad", ME);
    let (status, why) = request(&me, der_v_x, t_m, 1.0);
    assert_eq!(status, ERROR);
    assert!(
        why.contains("must not be called in state Instantiated"),
        "{why}"
    );
    assert_eq!(me.setup_experiment(None, 0.0, None), OK);
    assert_eq!(me.enter_initialization_mode(), OK);
    assert_eq!(me.exit_initialization_mode(), OK);
    for (unknown, known, seed, message) in [
        (9999, t_m, 1.0, "unknown value reference 9999"),
        (der_v_x, 9999, 1.0, "unknown value reference 9999"),
        (der_v_x, fmu.vr("m"), 1.0, "'m' (vr 0) cannot be a known"),
        (
            der_v_x,
            fmu.vr("R_11"),
            1.0,
            "'R_11' (vr 206) cannot be a known",
        ),
        (t_m, p_x, 1.0, "'T_m' (vr 100) cannot be an unknown"),
        (der_v_x, t_m, f64::NAN, "seed 0 is not finite"),
    ] {
        let (status, why) = request(&me, unknown, known, seed);
        assert_eq!(status, ERROR, "{message}");
        assert!(why.contains(message), "{why} should say {message}");
    }
    // Still usable after the errors.
    assert_eq!(request(&me, der_v_x, t_m, 1.0).0, OK);
    // Co-Simulation: the states are the FMU's own, only inputs are knowns.
    let cs = fmu.instantiate("cs", CS);
    assert_eq!(cs.setup_experiment(None, 0.0, None), OK);
    assert_eq!(cs.enter_initialization_mode(), OK);
    assert_eq!(cs.exit_initialization_mode(), OK);
    let (status, why) = request(&cs, fmu.vr("v_x"), p_x, 1.0);
    assert_eq!(status, ERROR);
    assert!(why.contains("cannot be a known in Co-Simulation"), "{why}");
    let mut out = [1.0];
    assert_eq!(
        cs.get_directional_derivative(
            Some(&[p_x]),
            1,
            Some(&[t_m]),
            1,
            Some(&[1.0]),
            Some(&mut out)
        ),
        OK
    );
    assert_eq!(out, [0.0], "no output depends on an input");
}
