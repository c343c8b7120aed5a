//! The controller's first output derivatives (fmi2GetRealOutputDerivatives,
//! fmi3GetOutputDerivatives) are the rates of its outputs along the run the
//! next step takes: its states moving, time moving, and its inputs moving
//! as their derivatives say (FMI 2.0, set by fmi2SetRealInputDerivatives)
//! or held (FMI 3.0, which has no input derivatives).

use fmi_master::raw::{RawFmu, RawInstance, RawState, Version, CS, OK};
use heli::plant::{Plant, PlantInputs};
use heli::so3::{exp, hat};
use heli::{Physics, PlantParams};
use nalgebra::Matrix3;

fn fmus() -> [RawFmu; 2] {
    [
        RawFmu::linked2(fmi_master::linked_fns2!(heli_controller)),
        RawFmu::linked3(fmi_master::linked_fns3!(heli_controller)),
    ]
}

/// The measurement inputs in row order (p, v, R row by row, ω).
fn measurement(plant: &Plant) -> Vec<f64> {
    let s = &plant.state;
    let mut u: Vec<f64> = s.p.iter().chain(s.v.iter()).copied().collect();
    u.extend((0..9).map(|k| s.r[(k / 3, k % 3)]));
    u.extend(s.omega.iter());
    u
}

/// The measurement `s` after `u` moving at `rate` (p, v, ω linearly, R at
/// the body rate its derivative gives: R exp((Rᵀ Ṙ)^∨ s)).
fn moved(u: &[f64], rate: &[f64], s: f64) -> Vec<f64> {
    let mut v: Vec<f64> = u.iter().zip(rate).map(|(x, d)| x + d * s).collect();
    let r = Matrix3::from_fn(|i, j| u[6 + 3 * i + j]);
    let r_dot = Matrix3::from_fn(|i, j| rate[6 + 3 * i + j]);
    let r_s = r * exp(&(heli::so3::vee(&(r.transpose() * r_dot)) * s));
    for k in 0..9 {
        v[6 + k] = r_s[(k / 3, k % 3)];
    }
    v
}

/// Every output of the controller and its first derivatives at `t` of the
/// closed loop flown with heli's plant; `rate` is the measurement's rate
/// there (the plant's derivative).
struct Flown<'a> {
    inst: RawInstance<'a>,
    u: Vec<f64>,
    rate: Vec<f64>,
}

fn flown(fmu: &RawFmu, t: f64) -> Flown<'_> {
    let inst = fmu.instantiate("flown", CS);
    assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    let inputs: Vec<u32> = (100..118).collect();
    let actuators = ["T_m", "T_t", "a_s", "b_s"].map(|n| fmu.vr(n));
    let mut plant = Plant::new(PlantParams::default(), 0.0).unwrap();
    assert_eq!(inst.set_real(&inputs, &measurement(&plant)), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    let h = 1e-3;
    let mut commands = PlantInputs::default();
    for k in 0..(t / h).round() as usize {
        assert_eq!(inst.set_real(&inputs, &measurement(&plant)), OK);
        let mut y = [0.0; 4];
        assert_eq!(inst.get_real(&actuators, &mut y), OK);
        commands = PlantInputs {
            t_m: y[0],
            t_t: y[1],
            a_s: y[2],
            b_s: y[3],
            ..PlantInputs::default()
        };
        assert_eq!(inst.do_step(k as f64 * h, h), OK);
        plant.do_step(k as f64 * h, h, &commands).unwrap();
    }
    let u = measurement(&plant);
    assert_eq!(inst.set_real(&inputs, &u), OK);
    let d = plant.derivative(&plant.state, &commands);
    let mut rate: Vec<f64> = d.p.iter().chain(d.v.iter()).copied().collect();
    let r_dot = plant.state.r * hat(&plant.state.omega);
    rate.extend((0..9).map(|k| r_dot[(k / 3, k % 3)]));
    rate.extend(d.omega.iter());
    Flown { inst, u, rate }
}

#[test]
fn output_derivatives_are_the_rates_of_the_outputs_along_the_next_step() {
    for fmu in fmus() {
        for t in [2.0, 10.1, 31.0] {
            let Flown { inst, u, rate } = flown(&fmu, t);
            let inputs: Vec<u32> = (100..118).collect();
            let outputs = fmu.vrs("output");
            // FMI 2.0: the inputs move as their derivatives say; FMI 3.0:
            // held.
            let fmi2 = fmu.version_of_abi() == Version::Fmi2;
            let rate = if fmi2 { rate } else { vec![0.0; 18] };
            if fmi2 {
                assert_eq!(inst.set_input_derivatives(&inputs, &[1; 18], &rate), OK);
            }
            let mut dy = vec![f64::NAN; outputs.len()];
            let orders = vec![1; outputs.len()];
            assert_eq!(inst.get_output_derivatives(&outputs, &orders, &mut dy), OK);
            // The outputs at t, t + h, t + 2h along that run, and the
            // one-sided difference of second order (error h² y'''/3).
            let h = 1e-5;
            let mut start = RawState::null();
            assert_eq!(inst.get_fmu_state(Some(&mut start)), OK);
            let mut y = vec![vec![0.0; outputs.len()]; 3];
            for (k, yk) in y.iter_mut().enumerate() {
                assert_eq!(inst.set_fmu_state(Some(&start)), OK);
                if k > 0 {
                    if fmi2 {
                        assert_eq!(inst.set_input_derivatives(&inputs, &[1; 18], &rate), OK);
                    }
                    assert_eq!(inst.do_step(t, k as f64 * h), OK);
                    assert_eq!(inst.set_real(&inputs, &moved(&u, &rate, k as f64 * h)), OK);
                }
                assert_eq!(inst.get_real(&outputs, yk), OK);
            }
            inst.free_fmu_state(Some(&mut start));
            for (i, &vr) in outputs.iter().enumerate() {
                let fd = (-3.0 * y[0][i] + 4.0 * y[1][i] - y[2][i]) / (2.0 * h);
                // The difference's truncation h² |y'''| / 3, with the closed
                // loop's fastest modes near 70 rad/s |y'''| ≲ 5e3 |ẏ|, i.e.
                // 2e-7 |ẏ|; its round-off 1e-16 |y| / h ≤ 1e-9 (|y| ≤ 100);
                // an absolute floor for rates that pass through 0.
                let tolerance = 1e-6 * dy[i].abs() + 2e-7;
                assert!(
                    (dy[i] - fd).abs() <= tolerance,
                    "{:?} at {t} s: d vr {vr}/dt {} against the difference {fd}",
                    fmu.version_of_abi(),
                    dy[i]
                );
            }
        }
    }
}
