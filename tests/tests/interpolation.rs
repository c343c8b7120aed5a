//! Co-Simulation at longer steps, through the C ABIs: the plants' exact
//! first output derivatives (FMI 2.0 and 3.0) and the controller's input
//! derivatives (FMI 2.0), with their misuse refused like the rest of the
//! layer.

mod support;

use fmi_master::intermediate::IntermediateUpdate;
use fmi_master::recorder::Recorder;
use support::abi::*;

/// The plant's measurement outputs p, v, R (row by row), ω; the
/// controller's inputs of the same names have these minus 100.
const MEASUREMENT: std::ops::Range<u32> = 200..218;
const PLANT_INPUTS: [u32; 4] = [100, 101, 102, 103];

fn measurement_vrs() -> Vec<u32> {
    MEASUREMENT.collect()
}

/// A plant after initialisation and a second of flight with off-trim
/// rotor commands (so v, R and ω all move).
fn flying(fmu: &RawFmu) -> RawInstance<'_> {
    let inst = fmu.instantiate("plant", CS);
    assert_eq!(inst.setup_experiment(None, 0.0, Some(10.0)), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_eq!(inst.set_real(&PLANT_INPUTS, &[83.0, 7.4, 0.01, -0.012]), OK);
    for k in 0..100 {
        assert_eq!(inst.do_step(k as f64 * 0.01, 0.01), OK);
    }
    inst
}

fn outputs(inst: &RawInstance<'_>) -> Vec<f64> {
    let vrs = measurement_vrs();
    let mut y = vec![0.0; vrs.len()];
    assert_eq!(inst.get_real(&vrs, &mut y), OK);
    y
}

#[test]
fn a_plants_output_derivatives_are_the_rates_of_its_outputs() {
    for version in Version::ALL {
        for id in ["heli_plant", "heli_plant_hifi"] {
            let fmu = load(id, version);
            let inst = flying(&fmu);
            let vrs = measurement_vrs();
            let mut dy = vec![f64::NAN; vrs.len()];
            assert_eq!(inst.get_output_derivatives(&vrs, &[1; 18], &mut dy), OK);
            let y = outputs(&inst);
            // ṗ is v exactly; Ṙ = R ω^× (R row by row at y[6..15], ω at y[15..]).
            assert_eq!(&dy[0..3], &y[3..6], "{id} {version:?}");
            let (r, w) = (&y[6..15], &y[15..18]);
            let hat = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
            for i in 0..3 {
                for j in 0..3 {
                    let rw: f64 = (0..3).map(|k| r[3 * i + k] * hat[k][j]).sum();
                    assert!((dy[6 + 3 * i + j] - rw).abs() < 1e-14, "{id} Ṙ[{i}{j}]");
                }
            }
            // v̇ and ω̇ against the difference over 0.1 ms (inputs held).
            let mut state = RawState::null();
            assert_eq!(inst.get_fmu_state(Some(&mut state)), OK);
            let t = 1.0;
            let h = 1e-4;
            assert_eq!(inst.do_step(t, h), OK);
            let ahead = outputs(&inst);
            assert_eq!(inst.set_fmu_state(Some(&state)), OK);
            let mut dy_ahead = vec![0.0; vrs.len()];
            assert_eq!(inst.do_step(t, h), OK);
            assert_eq!(
                inst.get_output_derivatives(&vrs, &[1; 18], &mut dy_ahead),
                OK
            );
            for k in [3, 4, 5, 15, 16, 17] {
                // (y(t+h) - y(t))/h against the trapezoid of the rates.
                let fd = (ahead[k] - y[k]) / h;
                let trapezoid = 0.5 * (dy[k] + dy_ahead[k]);
                assert!(
                    (fd - trapezoid).abs() <= 1e-6 * (1.0 + trapezoid.abs()),
                    "{id} {version:?} vr {}: {fd} vs {trapezoid}",
                    vrs[k]
                );
            }
            assert_eq!(inst.free_fmu_state(Some(&mut state)), OK);
        }
    }
}

#[test]
fn output_derivative_requests_out_of_range_are_errors_with_a_message() {
    for version in Version::ALL {
        let fmu = plant(version);
        let inst = flying(&fmu);
        let mut out = [0.0];
        // Twice: the second time after a valid request, which the layer
        // remembers.
        for _ in 0..2 {
            for (vrs, order, named) in [
                ([200], 2, "outside 1..=1 (maxOutputDerivativeOrder)"),
                ([200], 0, "order 0"),
                ([100], 1, "'T_m' (vr 100) is not an output"),
                ([999], 1, "unknown value reference 999"),
            ] {
                inst.log.clear();
                assert_eq!(inst.get_output_derivatives(&vrs, &[order], &mut out), ERROR);
                let e = inst.log.errors().pop().unwrap_or_default();
                assert!(e.contains(named), "{version:?}: {e}");
            }
            // Usable after each: a valid request still answers.
            assert_eq!(inst.get_output_derivatives(&[200], &[1], &mut out), OK);
        }
        // Before initialisation it is not allowed.
        let fresh = fmu.instantiate("fresh", CS);
        assert_eq!(fresh.get_output_derivatives(&[200], &[1], &mut out), ERROR);
    }
    // The controller declares order 1 (vr 200 is its T_m).
    for version in Version::ALL {
        let fmu = controller(version);
        let inst = fmu.instantiate("controller", CS);
        assert_eq!(inst.enter_initialization_mode(), OK);
        assert_eq!(inst.exit_initialization_mode(), OK);
        let mut out = [0.0];
        assert_eq!(inst.get_output_derivatives(&[200], &[2], &mut out), ERROR);
        let e = inst.log.errors().pop().unwrap_or_default();
        assert!(
            e.contains("outside 1..=1 (maxOutputDerivativeOrder)"),
            "{e}"
        );
        assert_eq!(inst.get_output_derivatives(&[200], &[1], &mut out), OK);
    }
}

/// The controller's internal states (σ̂, ς̂ and the filter) after a step.
fn internal(inst: &RawInstance<'_>) -> Vec<f64> {
    let vrs: Vec<u32> = (214..220).chain(230..236).collect();
    let mut x = vec![0.0; vrs.len()];
    assert_eq!(inst.get_real(&vrs, &mut x), OK);
    x
}

/// The measurement rates of a helicopter moving at v with body rate ω:
/// ṗ = v, v̇ = a, Ṙ = R ω^× (R = I here), ω̇.
fn rates() -> (Vec<u32>, Vec<f64>) {
    let (w, a) = ([0.05, -0.1, 0.02], [0.4, -0.3, 0.2]);
    let r_dot = [0.0, -w[2], w[1], w[2], 0.0, -w[0], -w[1], w[0], 0.0];
    let mut values = vec![0.3, 0.1, -0.2];
    values.extend(a);
    values.extend(r_dot);
    values.extend([0.01, 0.02, -0.03]);
    ((100..118).collect(), values)
}

#[test]
fn input_derivatives_move_the_controllers_inputs_over_one_step_only() {
    let fmu = controller(Version::Fmi2);
    let (vrs, values) = rates();
    let h = 0.01;
    // Held inputs.
    let held = hovering(&fmu);
    let mut start = RawState::null();
    assert_eq!(held.get_fmu_state(Some(&mut start)), OK);
    assert_eq!(held.do_step(0.0, h), OK);
    let after_held = internal(&held);
    assert_eq!(held.do_step(h, h), OK);
    let after_two_held = internal(&held);

    // Zero derivatives: the held step, bit for bit.
    assert_eq!(held.set_fmu_state(Some(&start)), OK);
    assert_eq!(held.set_input_derivatives(&vrs, &[1; 18], &[0.0; 18]), OK);
    assert_eq!(held.do_step(0.0, h), OK);
    assert_eq!(internal(&held), after_held);

    // Derivatives: another step; the next, without them, is a held step
    // again from where the first ended.
    assert_eq!(held.set_fmu_state(Some(&start)), OK);
    assert_eq!(held.set_input_derivatives(&vrs, &[1; 18], &values), OK);
    let mut second = vec![0.0; 18];
    second[3..6].copy_from_slice(&[0.1, 0.1, -0.1]);
    assert_eq!(held.set_input_derivatives(&vrs, &[2; 18], &second), OK);
    assert_eq!(held.do_step(0.0, h), OK);
    let after_moving = internal(&held);
    assert_ne!(after_moving, after_held);
    let mut mid = RawState::null();
    assert_eq!(held.get_fmu_state(Some(&mut mid)), OK);
    assert_eq!(held.do_step(h, h), OK);
    let after_moving_then_held = internal(&held);
    assert_ne!(after_moving_then_held, after_two_held);
    // From `mid` a fresh held step gives the same: nothing carried over.
    assert_eq!(held.set_fmu_state(Some(&mid)), OK);
    assert_eq!(held.do_step(h, h), OK);
    assert_eq!(internal(&held), after_moving_then_held);

    // Derivatives set, then the state saved and serialized: the rollback
    // brings them back and reproduces the step bit for bit.
    assert_eq!(held.set_fmu_state(Some(&start)), OK);
    assert_eq!(held.set_input_derivatives(&vrs, &[1; 18], &values), OK);
    assert_eq!(held.set_input_derivatives(&vrs, &[2; 18], &second), OK);
    let bytes = held.serialized_state().expect("serialize");
    assert_eq!(held.do_step(0.0, h), OK);
    assert_eq!(internal(&held), after_moving);
    let other = hovering(&fmu);
    let mut restored = RawState::null();
    assert_eq!(
        other.de_serialize_fmu_state(Some(&bytes), bytes.len(), Some(&mut restored)),
        OK
    );
    assert_eq!(other.set_fmu_state(Some(&restored)), OK);
    assert_eq!(other.do_step(0.0, h), OK);
    assert_eq!(internal(&other), after_moving);
}

#[test]
fn the_controllers_output_derivatives_answer_any_request_of_its_outputs() {
    // A value reference may stand more than once in a request, so a request
    // may be longer than the outputs are many; with input derivatives set,
    // each answer is still the one asked alone.
    let fmu = controller(Version::Fmi2);
    let inst = hovering(&fmu);
    let (vrs, values) = rates();
    assert_eq!(inst.set_input_derivatives(&vrs, &[1; 18], &values), OK);
    let actuators = [200, 201, 202, 203];
    let mut alone = [f64::NAN; 4];
    assert_eq!(
        inst.get_output_derivatives(&actuators, &[1; 4], &mut alone),
        OK
    );
    let repeated: Vec<u32> = actuators.iter().copied().cycle().take(40).collect();
    let mut answers = vec![f64::NAN; repeated.len()];
    assert_eq!(
        inst.get_output_derivatives(&repeated, &vec![1; repeated.len()], &mut answers),
        OK
    );
    for (k, answer) in answers.iter().enumerate() {
        assert_eq!(answer.to_bits(), alone[k % 4].to_bits(), "answer {k}");
    }
    assert_eq!(inst.do_step(0.0, 0.01), OK);
}

#[test]
fn input_derivative_misuse_is_an_error_with_a_message_and_changes_nothing() {
    let fmu = controller(Version::Fmi2);
    let inst = hovering(&fmu);
    let mut start = RawState::null();
    assert_eq!(inst.get_fmu_state(Some(&mut start)), OK);
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    let held = internal(&inst);
    for (vrs, order, value, named) in [
        (
            [100, 101],
            [1, 3],
            [0.5, 0.5],
            "order 3 for 'p_y' (vr 101) is outside 1..=2",
        ),
        (
            [100, 200],
            [1, 1],
            [0.5, 0.5],
            "'T_m' (vr 200) is not an input",
        ),
        (
            [100, 50],
            [1, 1],
            [0.5, 0.5],
            "value reference 50 ('reference') is not a Real variable",
        ),
        (
            [100, 777],
            [1, 1],
            [0.5, 0.5],
            "unknown value reference 777",
        ),
        ([100, 101], [1, 1], [0.5, f64::NAN], "is not finite"),
    ] {
        assert_eq!(inst.set_fmu_state(Some(&start)), OK);
        inst.log.clear();
        assert_eq!(inst.set_input_derivatives(&vrs, &order, &value), ERROR);
        let e = inst.log.errors().pop().unwrap_or_default();
        assert!(e.contains(named), "{e}");
        // The rejected call set nothing: the step is the held one.
        assert_eq!(inst.do_step(0.0, 0.01), OK);
        assert_eq!(internal(&inst), held, "{named}");
    }
    // The arrays of a valid request, which the layer remembers: the values
    // are checked still.
    assert_eq!(inst.set_fmu_state(Some(&start)), OK);
    assert_eq!(
        inst.set_input_derivatives(&[100, 101], &[1, 1], &[0.5, 0.5]),
        OK
    );
    assert_eq!(inst.set_fmu_state(Some(&start)), OK);
    inst.log.clear();
    assert_eq!(
        inst.set_input_derivatives(&[100, 101], &[1, 1], &[0.5, f64::NAN]),
        ERROR
    );
    let e = inst.log.errors().pop().unwrap_or_default();
    assert!(e.contains("is not finite"), "{e}");
    assert_eq!(inst.do_step(0.0, 0.01), OK);
    assert_eq!(internal(&inst), held, "after a remembered request's NaN");
    // Model Exchange has no input derivatives; the plant takes orders 1, 2.
    let me = fmu.instantiate("me", ME);
    assert_eq!(me.set_input_derivatives(&[100], &[1], &[0.5]), ERROR);
    let plant_fmu = plant(Version::Fmi2);
    let p = flying(&plant_fmu);
    assert_eq!(
        p.set_input_derivatives(&[100, 101], &[1, 2], &[0.5, 0.1]),
        OK
    );
    p.log.clear();
    assert_eq!(p.set_input_derivatives(&[100], &[3], &[0.5]), ERROR);
    let e = p.log.errors().pop().unwrap_or_default();
    assert!(
        e.contains("order 3 for 'T_m' (vr 100) is outside 1..=2"),
        "{e}"
    );
}

/// The FMI 3.0 controller with the master's intermediate-update callback,
/// setting `required`, at hover.
fn hovering_intermediate<'a>(fmu: &'a RawFmu, required: &[u32]) -> RawInstance<'a> {
    let rec = std::sync::Arc::new(Recorder::default());
    let inst = fmu
        .instantiate_intermediate(c"intermediate", Some(required), required.len(), &rec)
        .unwrap_or_else(|| panic!("instantiation failed: {:?}", rec.all()));
    hover(inst)
}

/// The measurement `s` after the step's start from its values `u0` and
/// rates of orders 1 and 2, as a master extrapolates it: u + u' s + u'' s²/2,
/// R on SO(3) at the body rates (Rᵀ Ṙ)^∨ and (Rᵀ R̈)^∨.
fn extrapolated(u0: &[f64], rates: [&[f64]; 2], s: f64) -> Vec<f64> {
    use nalgebra::Matrix3;
    let half_s2 = 0.5 * s * s;
    let mut u: Vec<f64> = (0..u0.len())
        .map(|i| u0[i] + (rates[0][i] * s + rates[1][i] * half_s2))
        .collect();
    let matrix = |x: &[f64]| Matrix3::from_row_slice(&x[6..15]);
    let r0 = matrix(u0);
    let [omega, omega_dot] = rates.map(|d| heli::so3::vee(&(r0.transpose() * matrix(d))));
    let r = r0 * heli::so3::exp(&(omega * s + omega_dot * half_s2));
    for i in 0..3 {
        for j in 0..3 {
            u[6 + 3 * i + j] = r[(i, j)];
        }
    }
    u
}

#[test]
fn fmi3_intermediate_inputs_are_fmi2_input_derivatives_evaluated_by_the_master() {
    let (vrs, first) = rates();
    let mut second = vec![0.0; 18];
    second[3..6].copy_from_slice(&[0.1, 0.1, -0.1]);
    let h = 0.01;

    // FMI 2.0: the rates as input derivatives.
    let fmu2 = controller(Version::Fmi2);
    let two = hovering(&fmu2);
    assert_eq!(two.set_input_derivatives(&vrs, &[1; 18], &first), OK);
    assert_eq!(two.set_input_derivatives(&vrs, &[2; 18], &second), OK);
    assert_eq!(two.do_step(0.0, h), OK);

    // FMI 3.0: the same extrapolation, set by the master when called back.
    let fmu3 = controller(Version::Fmi3);
    let three = hovering_intermediate(&fmu3, &vrs);
    let mut u0 = vec![0.0; 18];
    assert_eq!(three.get_real(&vrs, &mut u0), OK);
    let mut calls = Vec::new();
    let mut answer = |update: IntermediateUpdate, inst: &RawInstance<'_>| {
        calls.push(update);
        let u = extrapolated(&u0, [&first, &second], update.time);
        assert_eq!(inst.set_real(&vrs, &u), OK);
    };
    assert_eq!(three.do_step_intermediate(0.0, h, &mut answer), OK);
    assert!(three.log.errors().is_empty(), "{:?}", three.log.errors());

    // The same law at the same inputs, but for the start of each substep
    // after the first, which takes the inputs of the last one's end (the
    // same time to an ulp).
    for (a, b) in internal(&three).iter().zip(internal(&two)) {
        assert!((a - b).abs() <= 1e-13 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // Asked inside the step, once per RK4 stage time after its start (two
    // per 1 ms substep), in increasing order, for inputs only.
    assert_eq!(calls.len(), 20);
    assert!(calls.windows(2).all(|w| w[0].time < w[1].time));
    assert!(calls.iter().all(|c| c.time > 0.0 && c.time <= h + 1e-15));
    assert!(calls
        .iter()
        .all(|c| c.set_requested && !c.get_allowed && !c.step_finished && !c.can_return_early));
    // The values set last remain the inputs.
    let mut after = vec![0.0; 18];
    assert_eq!(three.get_real(&vrs, &mut after), OK);
    assert_eq!(after, extrapolated(&u0, [&first, &second], calls[19].time));
}

#[test]
fn fmi3_intermediate_update_misuse_is_refused_with_a_message_and_changes_nothing() {
    let fmu = controller(Version::Fmi3);
    let h = 0.01;
    let held_inst = hovering(&fmu);
    assert_eq!(held_inst.do_step(0.0, h), OK);
    let held = internal(&held_inst);

    let inst = hovering_intermediate(&fmu, &[100]);
    let mut statuses = Vec::new();
    let mut misuse = |_: IntermediateUpdate, inst: &RawInstance<'_>| {
        statuses.push(inst.set_real(&[101], &[0.5])); // not required
        statuses.push(inst.set_real(&[100], &[f64::NAN]));
        statuses.push(inst.set_real(&[100, 101], &[0.5, 0.5])); // one of them not required
        let mut y = [0.0];
        statuses.push(inst.get_real(&[200], &mut y)); // no intermediate outputs
        statuses.push(inst.set_integer(&[50], &[1]));
        statuses.push(inst.do_step(0.0, h));
    };
    assert_eq!(inst.do_step_intermediate(0.0, h, &mut misuse), OK);
    assert_eq!(statuses.len(), 6 * 20);
    assert!(statuses.iter().all(|&s| s == ERROR), "{statuses:?}");
    let errors = inst.log.errors();
    for named in [
        "fmi3SetFloat64: value reference 101 is not among the requiredIntermediateVariables",
        "fmi3SetFloat64: value NaN for 'p_x' (vr 100) is not finite",
        "fmi3GetFloat64: not allowed in Intermediate Update Mode",
        "fmi3SetInt32: not allowed in Intermediate Update Mode",
        "fmi3DoStep: not allowed in Intermediate Update Mode",
    ] {
        assert!(
            errors.iter().any(|e| e.contains(named)),
            "{named}: {errors:?}"
        );
    }
    // Nothing set: the held inputs' step, to rounding.
    for (a, b) in internal(&inst).iter().zip(&held) {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} vs {b}");
    }
    // Usable after: the next step goes on.
    assert_eq!(inst.do_step_intermediate(h, h, &mut |_, _| {}), OK);
}

#[test]
fn fmi3_intermediate_variables_are_the_controllers_real_inputs() {
    let rec = std::sync::Arc::new(Recorder::default());
    let ctrl = controller(Version::Fmi3);
    for (fmu, required, n, named) in [
        (
            &ctrl,
            Some(&[100, 0][..]),
            2,
            "'l_p' (vr 0) is not an intermediate variable",
        ),
        (
            &ctrl,
            Some(&[100, 777][..]),
            2,
            "unknown value reference 777",
        ),
        (
            &ctrl,
            None,
            2,
            "requiredIntermediateVariables is a null pointer",
        ),
        (
            &plant(Version::Fmi3),
            Some(&[100, 0][..]),
            2,
            "'m' (vr 0) is not an intermediate variable",
        ),
    ] {
        rec.clear();
        assert!(fmu
            .instantiate_intermediate(c"x", required, n, &rec)
            .is_none());
        let e = rec.errors().pop().unwrap_or_default();
        assert!(e.contains(named), "{e}");
    }
    // The callback with nothing to set: held inputs, bit for bit, and no
    // callback.
    let held_inst = hovering(&ctrl);
    assert_eq!(held_inst.do_step(0.0, 0.01), OK);
    let inst = hovering_intermediate(&ctrl, &[]);
    let mut called = 0;
    assert_eq!(
        inst.do_step_intermediate(0.0, 0.01, &mut |_, _| called += 1),
        OK
    );
    assert_eq!(called, 0);
    assert_eq!(internal(&inst), internal(&held_inst));
}

/// A smooth history of the plant's rotor commands T_m, T_t, a_s, b_s, and
/// its first derivative.
fn commands_at(t: f64) -> ([f64; 4], [f64; 4]) {
    let (a, b, c, d) = (2.0 * t, 3.0 * t, 1.7 * t, 2.3 * t);
    (
        [
            80.4 + 3.0 * a.sin(),
            6.9 + 0.5 * b.sin(),
            0.02 * c.sin(),
            -0.0076 + 0.02 * d.cos(),
        ],
        [
            6.0 * a.cos(),
            1.5 * b.cos(),
            0.034 * c.cos(),
            -0.046 * d.sin(),
        ],
    )
}

/// The plant's outputs p, v, R, ω after `stop` s driven by the history:
/// Model Exchange with RK4 at 0.1 ms, the commands exact at every stage
/// (the reference).
fn driven_exactly(fmu: &RawFmu, stop: f64) -> Vec<f64> {
    let inst = fmu.instantiate("exact", ME);
    assert_eq!(inst.setup_experiment(None, 0.0, Some(stop)), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    let mut info = fmi_master::sys2::fmi2EventInfo::default();
    assert_eq!(inst.new_discrete_states(Some(&mut info)), OK);
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    let n = fmu.n_states;
    let mut x = vec![0.0; n];
    assert_eq!(inst.get_continuous_states(Some(&mut x), n), OK);
    let rate = |t: f64, x: &[f64]| {
        assert_eq!(inst.set_time(t), OK);
        assert_eq!(inst.set_continuous_states(Some(x), n), OK);
        assert_eq!(inst.set_real(&PLANT_INPUTS, &commands_at(t).0), OK);
        let mut dx = vec![0.0; n];
        assert_eq!(inst.get_derivatives(Some(&mut dx), n), OK);
        dx
    };
    let h = 1e-4;
    let steps = (stop / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        let shifted = |x: &[f64], d: &[f64], s: f64| -> Vec<f64> {
            x.iter().zip(d).map(|(a, b)| a + s * b).collect()
        };
        let k1 = rate(t, &x);
        let k2 = rate(t + 0.5 * h, &shifted(&x, &k1, 0.5 * h));
        let k3 = rate(t + 0.5 * h, &shifted(&x, &k2, 0.5 * h));
        let k4 = rate(t + h, &shifted(&x, &k3, h));
        for i in 0..n {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    assert_eq!(inst.set_continuous_states(Some(&x), n), OK);
    outputs(&inst)
}

/// How the plant's commands reach it between communication points.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Commands {
    Held,
    /// FMI 2.0: fmi2SetRealInputDerivatives of order 1 at each point.
    Derivatives,
    /// FMI 3.0: set by the master in each intermediate-update callback,
    /// extrapolated to first order as the FMI 2.0 plant does itself.
    Intermediate,
}

/// The plant in Co-Simulation at the step `h` to `stop`, its commands at
/// each communication point from the history: its outputs at `stop` and
/// the times it asked for its inputs inside the steps.
fn driven_in_steps(fmu: &RawFmu, stop: f64, h: f64, how: Commands) -> (Vec<f64>, Vec<f64>) {
    let rec = std::sync::Arc::new(Recorder::default());
    let inst = match how {
        Commands::Intermediate => fmu
            .instantiate_intermediate(c"plant", Some(&PLANT_INPUTS), 4, &rec)
            .expect("instantiate with the callback"),
        _ => fmu.instantiate("plant", CS),
    };
    assert_eq!(inst.setup_experiment(None, 0.0, Some(stop)), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    let mut asked = Vec::new();
    for k in 0..(stop / h).round() as usize {
        let t = k as f64 * h;
        let (u, du) = commands_at(t);
        assert_eq!(inst.set_real(&PLANT_INPUTS, &u), OK);
        let status = match how {
            Commands::Held => inst.do_step(t, h),
            Commands::Derivatives => {
                assert_eq!(inst.set_input_derivatives(&PLANT_INPUTS, &[1; 4], &du), OK);
                inst.do_step(t, h)
            }
            Commands::Intermediate => {
                inst.do_step_intermediate(t, h, &mut |update: IntermediateUpdate, inst| {
                    let s = update.time - t;
                    asked.push(update.time);
                    let moved: Vec<f64> = (0..4).map(|i| u[i] + du[i] * s).collect();
                    assert_eq!(inst.set_real(&PLANT_INPUTS, &moved), OK);
                })
            }
        };
        assert_eq!(status, OK, "{how:?} at {t}: {:?}", inst.log.errors());
    }
    (outputs(&inst), asked)
}

#[test]
fn a_plant_follows_its_commands_between_communication_points_with_input_derivatives() {
    let stop = 2.0;
    for id in ["heli_plant", "heli_plant_hifi"] {
        let reference = driven_exactly(&load(id, Version::Fmi2), stop);
        // The distance from the reference in p (m), v (m/s) and ω (rad/s).
        let distance = |y: &[f64]| {
            [0..3, 3..6, 15..18]
                .map(|r| r.map(|i| (y[i] - reference[i]).powi(2)).sum::<f64>().sqrt())
        };
        for h in [0.005, 0.01] {
            let (held, _) = driven_in_steps(&load(id, Version::Fmi2), stop, h, Commands::Held);
            let (moving, _) =
                driven_in_steps(&load(id, Version::Fmi2), stop, h, Commands::Derivatives);
            let (asked_for, times) =
                driven_in_steps(&load(id, Version::Fmi3), stop, h, Commands::Intermediate);
            // The same extrapolation, by the FMU (FMI 2.0) or the master.
            assert_eq!(moving, asked_for, "{id} at {h}");
            let (d_held, d_moving) = (distance(&held), distance(&moving));
            eprintln!("{id} at {h} s: held {d_held:?}, input derivatives {d_moving:?}");
            for k in 0..3 {
                assert!(
                    d_moving[k] * 10.0 < d_held[k],
                    "{id} at {h} s: {d_moving:?} not ten times closer than {d_held:?}"
                );
            }
            // Asked at each substep's middle and end, once each, in order.
            let per_step = 2 * (h / 1e-3).round() as usize;
            assert_eq!(times.len(), per_step * (stop / h).round() as usize);
            assert!(times.windows(2).all(|w| w[0] < w[1]));
        }
    }
}
