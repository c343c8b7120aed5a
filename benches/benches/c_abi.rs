//! Through the exported C ABI of the built shared libraries, loaded with
//! dlopen as a master does (build them first:
//! `cargo build --release -p fmu-controller -p fmu-plant -p fmu-plant-hifi`).

mod common;

use std::hint::black_box;
use std::time::{Duration, Instant};

use std::sync::Arc;

use benches::{controller_path, plant_path, Fmu, FmuState, Instance, Version};
use criterion::{criterion_group, criterion_main, Criterion};
use fmi_master::intermediate::IntermediateUpdate;
use fmi_master::raw::{RawFmu, RawInstance, RawState, CS};
use fmi_master::recorder::Recorder;

const H: f64 = 1e-3;
const STOP: f64 = 1e9;
/// Steps between untimed resets to the initial state (10 s of model time).
const CHUNK: u64 = 10_000;

/// Plant outputs that feed the controller (p, v, R, ω: vr 200..=217).
const PLANT_TO_CONTROLLER: usize = 18;
/// Controller outputs that feed the plant (T_m, T_t, a_s, b_s).
const CONTROLLER_TO_PLANT: usize = 4;

fn saved(inst: &Instance<'_>) -> FmuState {
    let mut s = None;
    inst.get_state(&mut s);
    s.unwrap()
}

/// The names of the benchmarked calls in one version: FMI 2.0's keep the
/// names of the history in BENCHMARKS.md, FMI 3.0's carry an `fmi3` prefix.
struct Names {
    prefix: &'static str,
    get: &'static str,
    set: &'static str,
    state: &'static str,
}

const NAMES: [Names; 2] = [
    Names {
        prefix: "",
        get: "fmi2GetReal",
        set: "fmi2SetReal",
        state: "fmi2GetFMUstate+fmi2SetFMUstate",
    },
    Names {
        prefix: "fmi3 ",
        get: "fmi3GetFloat64",
        set: "fmi3SetFloat64",
        state: "fmi3GetFMUState+fmi3SetFMUState",
    },
];

fn per_fmu(c: &mut Criterion, names: &Names, label: &str, fmu: &Fmu) {
    let label = format!("{}{label}", names.prefix);
    c.bench_function(&format!("c_abi/{label} instantiate+initialise"), |b| {
        b.iter_custom(|iters| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                let start = Instant::now();
                let inst = fmu.instantiate_initialised(black_box("bench"), 0.0, STOP);
                total += start.elapsed();
                drop(inst); // fmi2FreeInstance, untimed
            }
            total
        })
    });

    let inst = fmu.instantiate_initialised("bench", 0.0, STOP);
    let outputs = fmu.vrs("output");
    let inputs = fmu.vrs("input");
    let mut out = vec![0.0; outputs.len()];
    let mut inp = vec![0.0; inputs.len()];
    // Inputs at their start values, read back so setting them changes nothing.
    for (v, x) in inputs.iter().zip(inp.iter_mut()) {
        inst.get_real(std::slice::from_ref(v), std::slice::from_mut(x));
    }
    c.bench_function(
        &format!("c_abi/{label} {} all {} outputs", names.get, outputs.len()),
        |b| b.iter(|| inst.get_real(black_box(&outputs), black_box(&mut out))),
    );
    c.bench_function(
        &format!("c_abi/{label} {} all {} inputs", names.set, inputs.len()),
        |b| b.iter(|| inst.set_real(black_box(&inputs), black_box(&inp))),
    );
    let mut state = Some(saved(&inst));
    c.bench_function(&format!("c_abi/{label} {}", names.state), |b| {
        b.iter(|| {
            inst.get_state(&mut state);
            inst.set_state(state.as_ref().unwrap());
        })
    });
    inst.free_state(state.take().unwrap());
}

fn controller_step(c: &mut Criterion, names: &Names, ctl_fmu: &Fmu, plant_fmu: &Fmu) {
    let p = names.prefix;
    // Controller inputs: the plant's initial outputs.
    let plant = plant_fmu.instantiate_initialised("plant", 0.0, STOP);
    let p_out = plant_fmu.vrs("output");
    let mut meas = vec![0.0; p_out.len()];
    plant.get_real(&p_out, &mut meas);
    let ctl = ctl_fmu.instantiate_initialised("controller", 0.0, STOP);
    let c_in = ctl_fmu.vrs("input");
    ctl.set_real(&c_in[..PLANT_TO_CONTROLLER], &meas[..PLANT_TO_CONTROLLER]);
    let c_out = ctl_fmu.vrs("output");
    let mut u = vec![0.0; c_out.len()];
    ctl.get_real(&c_out, &mut u);
    ctl.do_step(0.0, H); // arms the command filter
    let start = saved(&ctl);
    let coupled = &c_out[..CONTROLLER_TO_PLANT];
    for (name, outputs) in [
        ("controller getReal 4 outputs + doStep 1ms", coupled),
        ("controller getReal all outputs + doStep 1ms", &c_out[..]),
    ] {
        c.bench_function(&format!("c_abi/{p}{name}"), |b| {
            b.iter_custom(|iters| {
                common::chunked(
                    iters,
                    CHUNK,
                    &mut u,
                    |_| ctl.set_state(&start),
                    |u, k| {
                        ctl.get_real(outputs, u);
                        ctl.do_step(H * (k + 1) as f64, H);
                    },
                )
            })
        });
    }
    // At a 10 ms step: inputs held, against the plant's output derivatives
    // read and set as the controller's input derivatives every step (FMI
    // 2.0; FMI 3.0 has no input derivatives).
    if p.is_empty() {
        let measured = &p_out[..PLANT_TO_CONTROLLER];
        let ones = [1; PLANT_TO_CONTROLLER];
        let mut rates = [0.0; PLANT_TO_CONTROLLER];
        plant.get_output_derivatives(measured, &ones, &mut rates);
        for with_derivatives in [false, true] {
            let name = if with_derivatives {
                "controller doStep 10ms with 18 input derivatives (+ the plant's getRealOutputDerivatives)"
            } else {
                "controller doStep 10ms, inputs held"
            };
            c.bench_function(&format!("c_abi/{name}"), |b| {
                b.iter_custom(|iters| {
                    common::chunked(
                        iters,
                        CHUNK / 10,
                        &mut rates,
                        |_| ctl.set_state(&start),
                        |rates, k| {
                            if with_derivatives {
                                plant.get_output_derivatives(measured, &ones, rates);
                                ctl.set_input_derivatives(
                                    &c_in[..PLANT_TO_CONTROLLER],
                                    &ones,
                                    rates,
                                );
                            }
                            ctl.do_step(H + 10.0 * H * k as f64, 10.0 * H);
                        },
                    )
                })
            });
        }
    }
    ctl.free_state(start);

    // Plant doStep at 1 ms with the controller's first command held.
    let p_in = plant_fmu.vrs("input");
    plant.set_real(&p_in[..CONTROLLER_TO_PLANT], &u[..CONTROLLER_TO_PLANT]);
    let start = saved(&plant);
    c.bench_function(&format!("c_abi/{p}plant doStep 1ms"), |b| {
        b.iter_custom(|iters| {
            common::chunked(
                iters,
                CHUNK,
                &mut (),
                |_| plant.set_state(&start),
                |_, k| plant.do_step(H * k as f64, H),
            )
        })
    });
    plant.free_state(start);
}

/// The full Jacobian of an FMU in Model Exchange at its start (a plant at
/// hover, the controller on the start measurement): every state derivative
/// and output over every state and input, one fmi2GetDirectionalDerivative
/// per known (target: ≤ 50 µs).
fn full_jacobian(c: &mut Criterion, label: &str, path: &std::path::Path) {
    use fmi_master::raw::{RawFmu, ME, OK};
    let fmu = RawFmu::load(path, Version::Fmi2).expect("the library loads");
    let inst = fmu.instantiate("jacobian", ME);
    assert_eq!(inst.setup_experiment(None, 0.0, None), OK);
    assert_eq!(inst.enter_initialization_mode(), OK);
    assert_eq!(inst.exit_initialization_mode(), OK);
    assert_eq!(inst.enter_continuous_time_mode(), OK);
    let derivatives: Vec<u32> = fmu
        .variables
        .iter()
        .filter(|v| v.name.starts_with("der("))
        .map(|v| v.vr)
        .collect();
    let states: Vec<u32> = derivatives
        .iter()
        .map(|&d| {
            let name = &fmu.variables.iter().find(|v| v.vr == d).unwrap().name;
            fmu.vr(&name["der(".len()..name.len() - 1])
        })
        .collect();
    let mut unknowns = derivatives;
    unknowns.extend(fmu.vrs("output"));
    let mut knowns = states;
    knowns.extend(fmu.vrs("input"));
    let mut column = vec![0.0; unknowns.len()];
    c.bench_function(
        &format!(
            "c_abi/{label} full Jacobian ({} unknowns x {} knowns) by fmi2GetDirectionalDerivative",
            unknowns.len(),
            knowns.len()
        ),
        |b| {
            b.iter(|| {
                for known in &knowns {
                    let status = inst.get_directional_derivative(
                        Some(&unknowns),
                        unknowns.len(),
                        Some(std::slice::from_ref(known)),
                        1,
                        Some(&[1.0]),
                        Some(&mut column),
                    );
                    black_box((status, &column));
                }
            })
        },
    );
}

/// The FMI 3.0 controller at a 10 ms step, inputs held against its inputs
/// set by the master in the intermediate-update callback at each of the 20
/// stage times inside the step (p, v, ω extrapolated linearly, R held).
fn controller_intermediate_step(c: &mut Criterion) {
    let fmu = RawFmu::load(&controller_path(), Version::Fmi3).expect("load");
    let vrs: Vec<u32> = (100..118).collect();
    let rec = Arc::new(Recorder::default());
    let hover = |inst: &RawInstance<'_>| {
        inst.setup_experiment(None, 0.0, Some(STOP));
        inst.set_integer(&[50], &[2]); // reference: hover
        inst.enter_initialization_mode();
        inst.exit_initialization_mode();
        inst.set_real(
            &[100, 101, 102, 103, 104, 105],
            &[0.2, -0.1, 9.5, 0.3, 0.1, -0.2],
        );
    };
    let held = fmu.instantiate("held", CS);
    let linked = fmu
        .instantiate_intermediate(c"intermediate", Some(&vrs), vrs.len(), &rec)
        .expect("instantiate with the callback");
    let mut rates = [0.0; PLANT_TO_CONTROLLER];
    rates[..6].copy_from_slice(&[0.3, 0.1, -0.2, 0.4, -0.3, 0.2]);
    rates[15..].copy_from_slice(&[0.01, 0.02, -0.03]);
    for (inst, with_callback) in [(&held, false), (&linked, true)] {
        hover(inst);
        let mut u0 = [0.0; PLANT_TO_CONTROLLER];
        inst.get_real(&vrs, &mut u0);
        let mut start = RawState::null();
        inst.get_fmu_state(Some(&mut start));
        let name = if with_callback {
            "fmi3 controller doStep 10ms with intermediate update (18 inputs set at 20 callbacks)"
        } else {
            "fmi3 controller doStep 10ms, inputs held"
        };
        let mut u = [0.0; PLANT_TO_CONTROLLER];
        let t0 = std::cell::Cell::new(0.0);
        let mut answer = |update: IntermediateUpdate, inst: &RawInstance<'_>| {
            let s = update.time - t0.get();
            for i in 0..PLANT_TO_CONTROLLER {
                u[i] = u0[i] + rates[i] * s;
            }
            inst.set_real(&vrs, &u);
        };
        c.bench_function(&format!("c_abi/{name}"), |b| {
            b.iter_custom(|iters| {
                common::chunked(
                    iters,
                    CHUNK / 10,
                    &mut (),
                    |_| {
                        inst.set_fmu_state(Some(&start));
                    },
                    |_, k| {
                        let t = 10.0 * H * k as f64;
                        if with_callback {
                            t0.set(t);
                            inst.do_step_intermediate(t, 10.0 * H, &mut answer);
                        } else {
                            inst.do_step(t, 10.0 * H);
                        }
                    },
                )
            })
        });
        inst.free_fmu_state(Some(&mut start));
    }
}

fn benches(c: &mut Criterion) {
    for (version, names) in Version::ALL.into_iter().zip(&NAMES) {
        let ctl = Fmu::load(&controller_path(), version);
        let plant = Fmu::load(&plant_path(), version);
        per_fmu(c, names, "controller", &ctl);
        per_fmu(c, names, "plant", &plant);
        controller_step(c, names, &ctl, &plant);
    }
    controller_intermediate_step(c);
    full_jacobian(c, "controller", &controller_path());
    full_jacobian(c, "plant", &plant_path());
    full_jacobian(
        c,
        "plant_hifi",
        &benches::lib_dir().join("libheli_plant_hifi.so"),
    );
}

criterion_group! {
    name = c_abi;
    config = common::config();
    targets = benches
}
criterion_main!(c_abi);
