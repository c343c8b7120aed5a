//! The core directly (no FMI): one controller step as a master drives it
//! (evaluate + do_step over 1 ms), and the plant's do_step at 1 ms (one RK4
//! substep) and 10 ms (ten substeps).

mod common;

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use heli::sim::{measure, plant_inputs};
use heli::{Controller, ControllerParams, Physics, Plant, PlantInputs, PlantParams, RefPoint};

/// Steps between untimed resets to the initial state (10 s of model time).
const CHUNK: u64 = 10_000;

fn controller(c: &mut Criterion) {
    let plant = Plant::new(PlantParams::default(), 0.0).unwrap();
    let meas = measure(&plant);
    let external = RefPoint::default();
    let mut start = Controller::new(ControllerParams::default(), 0.0).unwrap();
    // The first step arms the command filter; measure the steady path.
    start.do_step(0.0, 1e-3, &meas, &external).unwrap();
    let mut ctl = start.clone();
    c.bench_function("core/controller evaluate+do_step 1ms", |b| {
        b.iter_custom(|iters| {
            common::chunked(
                iters,
                CHUNK,
                &mut ctl,
                |ctl| ctl.clone_from(&start),
                |ctl, k| {
                    let t = 1e-3 * (k + 1) as f64;
                    let out = ctl.evaluate(t, black_box(&meas), &external).unwrap();
                    black_box(&out);
                    // As the FMU does: the outputs at t hold the first RK4 stage.
                    ctl.do_step_from(t, 1e-3, black_box(&meas), &external, out.first_stage())
                        .unwrap();
                },
            )
        })
    });
    c.bench_function("core/controller evaluate", |b| {
        b.iter(|| black_box(start.evaluate(black_box(1e-3), black_box(&meas), &external)))
    });
}

fn plant(c: &mut Criterion) {
    let start = Plant::new(PlantParams::default(), 0.0).unwrap();
    let ctl = Controller::new(ControllerParams::default(), 0.0).unwrap();
    // Inputs the controller commands at t = 0 (close to hover trim).
    let inputs: PlantInputs = plant_inputs(
        &ctl.evaluate(0.0, &measure(&start), &RefPoint::default())
            .unwrap(),
    );
    for (name, h) in [("1ms", 1e-3), ("10ms", 1e-2)] {
        let mut p = start;
        c.bench_function(&format!("core/plant do_step {name}"), |b| {
            b.iter_custom(|iters| {
                common::chunked(
                    iters,
                    (CHUNK as f64 * 1e-3 / h) as u64,
                    &mut p,
                    |p| p.clone_from(&start),
                    |p, k| {
                        p.do_step(h * k as f64, h, black_box(&inputs)).unwrap();
                    },
                )
            })
        });
    }
}

criterion_group! {
    name = benches;
    config = common::config();
    targets = controller, plant
}
criterion_main!(benches);
