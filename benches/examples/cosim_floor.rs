//! The floor under heli-cosim's Co-Simulation loop: the FMUs alone, making
//! the FMI calls that loop makes, from a native master that records nothing.
//! Per step: on a step the loop records (every `--every` steps) every output
//! of the plant read, its connected ones set on the controller, every output
//! of the controller read, its connected ones set on the plant; between
//! records the connected outputs only; with `--order 1` the plant's output
//! derivatives of the measurement read and set as the controller's input
//! derivatives (FMI 2.0), or (FMI 3.0, `--order 1`) read, and the
//! controller's intermediate-update callbacks answered by setting its inputs
//! to their values at the communication point (the same set calls, without
//! the extrapolation); with `--plant-order 1` the same the other way: the
//! controller's output derivatives of the actuators read and set as the
//! plant's input derivatives (FMI 2.0), or (FMI 3.0) read and the plant's
//! callbacks answered by setting its inputs held; where the controller was
//! not told its inputs' rates (FMI 3.0, or `--order 0`), with its
//! feedthrough along the measurement's rates added as heli-cosim adds it
//! (the plant's output derivatives read again, the controller's
//! directional derivative); then doStep of the controller and of the plant.
//! The initialisation is the loop's too (one exchange in initialization
//! mode).
//!
//! `benches/cosim_loop.py` runs it beside heli-cosim's loop in one sitting:
//!
//! ```sh
//! cargo build --release -p benches --example cosim_floor
//! target/release/examples/cosim_floor [--version 2|3] [--step 0.001] [--stop 60] [--order 0|1] \\
//!     [--plant-order 0|1] [--every 10] [--runs 1] [--against-order 0|1]
//! ```
//!
//! Prints one line per run: `floor_ms <wall time of the stepping> p_z <final p_z>`.
//! With `--against-order 0|1`, a second loop of that order flies beside the
//! first in alternating slices of 250 steps (both see the same drift of the
//! machine), and the line adds `against_ms <its wall time>`; it holds the
//! plant's inputs when it holds the controller's.

use std::ffi::CStr;
use std::sync::Arc;
use std::time::{Duration, Instant};

use benches::{arg, controller_path, plant_path, Version};
use fmi_master::intermediate::IntermediateUpdate;
use fmi_master::raw::{RawFmu, RawInstance, CS, OK};
use fmi_master::recorder::Recorder;

/// Panics unless the call returned OK.
fn ok(status: fmi_master::raw::Status, what: &str) {
    assert_eq!(status, OK, "{what}");
}

/// One direction of the exchange, as heli-cosim connects by name.
struct Link {
    outputs: Vec<u32>,
    connected_at: Vec<usize>,
    connected: Vec<u32>,
    inputs: Vec<u32>,
    all: Vec<f64>,
    values: Vec<f64>,
}

impl Link {
    fn new(source: &RawFmu, target: &RawFmu) -> Link {
        let (inputs, connected_at, _) = target.connect_from(source);
        let outputs = source.vrs("output");
        let connected = connected_at.iter().map(|&i| outputs[i]).collect();
        Link {
            all: vec![0.0; outputs.len()],
            values: vec![0.0; inputs.len()],
            outputs,
            connected_at,
            connected,
            inputs,
        }
    }

    fn exchange(&mut self, source: &RawInstance<'_>, target: &RawInstance<'_>) {
        ok(
            source.get_real_raw(Some(&self.outputs), self.outputs.len(), Some(&mut self.all)),
            "get",
        );
        for (v, &i) in self.values.iter_mut().zip(&self.connected_at) {
            *v = self.all[i];
        }
        ok(
            target.set_real_raw(Some(&self.inputs), self.inputs.len(), Some(&self.values)),
            "set",
        );
    }

    fn propagate(&mut self, source: &RawInstance<'_>, target: &RawInstance<'_>) {
        ok(
            source.get_real_raw(
                Some(&self.connected),
                self.connected.len(),
                Some(&mut self.values),
            ),
            "get",
        );
        ok(
            target.set_real_raw(Some(&self.inputs), self.inputs.len(), Some(&self.values)),
            "set",
        );
    }
}

/// The two FMUs' libraries and the loop's settings.
struct Setup {
    ctl_fmu: RawFmu,
    plant_fmu: RawFmu,
    step: f64,
    n: u64,
    every: u64,
}

/// One pair instantiated, initialised and stepped as heli-cosim's loop steps it.
struct Floor<'a> {
    setup: &'a Setup,
    ctl: RawInstance<'a>,
    plant: RawInstance<'a>,
    to_ctl: Link,
    to_plant: Link,
    order: usize,
    intermediate: bool,
    orders: Vec<i32>,
    rates: Vec<f64>,
    plant_order: usize,
    plant_intermediate: bool,
    /// whether heli-cosim adds the controller's feedthrough: where the
    /// controller was not told its inputs' rates (FMI 3.0, or order 0)
    adds_feedthrough: bool,
    actuator_orders: Vec<i32>,
    actuator_rates: Vec<f64>,
    feedthrough: Vec<f64>,
    k: u64,
}

impl<'a> Floor<'a> {
    fn new(setup: &'a Setup, order: usize, plant_order: usize) -> Floor<'a> {
        let (ctl_fmu, plant_fmu) = (&setup.ctl_fmu, &setup.plant_fmu);
        let fmi3 = ctl_fmu.version_of_abi() == Version::Fmi3;
        let (intermediate, plant_intermediate) = (order == 1 && fmi3, plant_order == 1 && fmi3);
        let mut to_ctl = Link::new(plant_fmu, ctl_fmu);
        let mut to_plant = Link::new(ctl_fmu, plant_fmu);
        let instantiate =
            |fmu: &'a RawFmu, name: &'static CStr, extrapolated: bool, required: &[u32]| {
                if extrapolated {
                    let rec = Arc::new(Recorder::default());
                    fmu.instantiate_intermediate(name, Some(required), required.len(), &rec)
                        .expect("the FMU instantiates")
                } else {
                    fmu.instantiate(name.to_str().expect("ASCII"), CS)
                }
            };
        let ctl = instantiate(ctl_fmu, c"controller", intermediate, &to_ctl.inputs);
        let plant = instantiate(plant_fmu, c"plant", plant_intermediate, &to_plant.inputs);
        for inst in [&ctl, &plant] {
            let stop = setup.n as f64 * setup.step;
            ok(inst.setup_experiment(None, 0.0, Some(stop)), "setup");
            ok(
                inst.enter_initialization_mode(),
                "enter initialization mode",
            );
        }
        to_ctl.exchange(&plant, &ctl);
        to_plant.exchange(&ctl, &plant);
        ok(ctl.exit_initialization_mode(), "exit initialization mode");
        ok(plant.exit_initialization_mode(), "exit initialization mode");
        let (n, n_actuators) = (to_ctl.connected.len(), to_plant.connected.len());
        Floor {
            setup,
            ctl,
            plant,
            to_ctl,
            to_plant,
            order,
            intermediate,
            orders: vec![1; n],
            rates: vec![0.0; n],
            plant_order,
            plant_intermediate,
            adds_feedthrough: plant_order == 1 && (fmi3 || order == 0),
            actuator_orders: vec![1; n_actuators],
            actuator_rates: vec![0.0; n_actuators],
            feedthrough: vec![0.0; n_actuators],
            k: 0,
        }
    }

    /// Up to `steps` steps; their wall time.
    fn steps(&mut self, steps: u64) -> Duration {
        let (step, every) = (self.setup.step, self.setup.every);
        let end = (self.k + steps).min(self.setup.n);
        let start = Instant::now();
        for k in self.k..end {
            let t = k as f64 * step;
            let (ctl, plant) = (&self.ctl, &self.plant);
            if k % every == 0 {
                self.to_ctl.exchange(plant, ctl);
                self.to_plant.exchange(ctl, plant);
            } else {
                self.to_ctl.propagate(plant, ctl);
                self.to_plant.propagate(ctl, plant);
            }
            if self.order == 1 {
                let measured = &self.to_ctl.connected;
                let rates = &mut self.rates;
                ok(
                    plant.get_output_derivatives(measured, &self.orders, rates),
                    "derivatives",
                );
                if !self.intermediate {
                    let inputs = &self.to_ctl.inputs;
                    ok(
                        ctl.set_input_derivatives(inputs, &self.orders, rates),
                        "derivatives",
                    );
                }
            }
            if self.plant_order == 1 {
                let actuators = &self.to_plant.connected;
                let rates = &mut self.actuator_rates;
                ok(
                    ctl.get_output_derivatives(actuators, &self.actuator_orders, rates),
                    "derivatives",
                );
                if self.adds_feedthrough {
                    let measured = &self.to_ctl.connected;
                    ok(
                        plant.get_output_derivatives(measured, &self.orders, &mut self.rates),
                        "derivatives",
                    );
                    let inputs = &self.to_ctl.inputs;
                    let dd = ctl.get_directional_derivative(
                        Some(actuators),
                        actuators.len(),
                        Some(inputs),
                        inputs.len(),
                        Some(&self.rates),
                        Some(&mut self.feedthrough),
                    );
                    ok(dd, "directional derivative");
                    for (r, d) in rates.iter_mut().zip(&self.feedthrough) {
                        *r += d;
                    }
                }
                if !self.plant_intermediate {
                    let inputs = &self.to_plant.inputs;
                    ok(
                        plant.set_input_derivatives(inputs, &self.actuator_orders, rates),
                        "derivatives",
                    );
                }
            }
            let h = (k + 1) as f64 * step - t;
            step_one(ctl, t, h, self.intermediate, &self.to_ctl);
            step_one(plant, t, h, self.plant_intermediate, &self.to_plant);
        }
        self.k = end;
        start.elapsed()
    }

    fn p_z(&self) -> f64 {
        let mut p_z = [0.0];
        let vr = [self.setup.plant_fmu.vr("p_z")];
        ok(
            self.plant.get_real_raw(Some(&vr), 1, Some(&mut p_z)),
            "get p_z",
        );
        p_z[0]
    }
}

/// doStep of `inst` over [t, t + h]; with `intermediate`, every callback
/// answered by setting the inputs `link` feeds to their values at t.
fn step_one(inst: &RawInstance<'_>, t: f64, h: f64, intermediate: bool, link: &Link) {
    if intermediate {
        let (required, held) = (&link.inputs, &link.values);
        let mut answer = |update: IntermediateUpdate, inst: &RawInstance<'_>| {
            if update.set_requested {
                let set = inst.set_real_raw(Some(required), required.len(), Some(held));
                ok(set, "intermediate set");
            }
        };
        ok(inst.do_step_intermediate(t, h, &mut answer), "doStep");
    } else {
        ok(inst.do_step(t, h), "doStep");
    }
}

const SLICE: u64 = 250;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let version = match arg(&args, "--version", "2").as_str() {
        "3" => Version::Fmi3,
        _ => Version::Fmi2,
    };
    let step: f64 = arg(&args, "--step", "0.001").parse().expect("--step");
    let stop: f64 = arg(&args, "--stop", "60").parse().expect("--stop");
    let order: usize = arg(&args, "--order", "0").parse().expect("--order");
    let plant_order: usize = arg(&args, "--plant-order", "0")
        .parse()
        .expect("--plant-order");
    let against: Option<usize> = args.iter().any(|a| a == "--against-order").then(|| {
        arg(&args, "--against-order", "0")
            .parse()
            .expect("--against-order")
    });
    let every: u64 = arg(&args, "--every", "10").parse().expect("--every");
    let runs: usize = arg(&args, "--runs", "1").parse().expect("--runs");
    assert!(
        order <= 1 && plant_order <= 1 && against.unwrap_or(0) <= 1,
        "orders 0 or 1"
    );

    let load = |path: &std::path::Path| {
        RawFmu::load(path, version)
            .expect("the FMU library loads (cargo run --release -p build-fmu)")
    };
    let (ctl_fmu, plant_fmu) = (load(&controller_path()), load(&plant_path()));
    let n = (stop / step).round() as u64;
    let setup = Setup {
        ctl_fmu,
        plant_fmu,
        step,
        n,
        every,
    };
    for _ in 0..runs {
        let mut first = Floor::new(&setup, order, plant_order);
        match against {
            None => {
                let wall = first.steps(n);
                println!(
                    "floor_ms {:.3} p_z {:.6}",
                    wall.as_secs_f64() * 1e3,
                    first.p_z()
                );
            }
            Some(other) => {
                let mut second = Floor::new(&setup, other, plant_order.min(other));
                let (mut a, mut b) = (Duration::ZERO, Duration::ZERO);
                for i in 0.. {
                    if first.k >= n {
                        break;
                    }
                    if i % 2 == 0 {
                        a += first.steps(SLICE);
                        b += second.steps(SLICE);
                    } else {
                        b += second.steps(SLICE);
                        a += first.steps(SLICE);
                    }
                }
                println!(
                    "floor_ms {:.3} p_z {:.6} against_ms {:.3}",
                    a.as_secs_f64() * 1e3,
                    first.p_z(),
                    b.as_secs_f64() * 1e3
                );
            }
        }
    }
}
