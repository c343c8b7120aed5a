//! The default experiment (60 s at 1 kHz; 5 s with BENCH_QUICK=1) through
//! the C ABI of both FMUs, coupled as a Co-Simulation master couples them:
//! plant getReal outputs -> controller setReal inputs -> controller getReal
//! outputs -> plant setReal inputs -> doStep controller -> doStep plant.
//! Prints the wall time of the stepping loop (median of 5 runs; 1 in quick
//! mode) and the real-time factor, through the FMI 2.0 and the FMI 3.0 ABI
//! of the same binaries (runs interleaved, with the ratio of the medians);
//! the in-process core loop (`heli::sim::run`) is timed alongside for the
//! FMI overhead.

use std::time::{Duration, Instant};

use benches::{controller_path, plant_path, quick, ClosedLoop, Fmu, Version, STEP};
use heli::sim::SimConfig;
use heli::{ControllerParams, PlantParams};

/// One closed-loop run; returns the loop's wall time and the final position.
fn fmu_run(ctl_fmu: &Fmu, plant_fmu: &Fmu, stop: f64) -> (Duration, [f64; 3]) {
    let mut lp = ClosedLoop::new(ctl_fmu, plant_fmu, stop);
    let n = (stop / STEP).round() as u64;
    let start = Instant::now();
    lp.steps(n);
    let wall = start.elapsed();
    (wall, lp.position())
}

fn core_run(stop: f64) -> (Duration, [f64; 3]) {
    let config = SimConfig {
        stop_time: stop,
        output_every: usize::MAX,
        ..SimConfig::default()
    };
    let mut last = [0.0; 3];
    let start = Instant::now();
    heli::sim::run(
        PlantParams::default(),
        ControllerParams::default(),
        &config,
        |s| last = s.plant.meas.p.into(),
    )
    .expect("core closed loop");
    (start.elapsed(), last)
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn report(label: &str, stop: f64, runs: Vec<Duration>, p: [f64; 3]) {
    let all: Vec<String> = runs
        .iter()
        .map(|d| format!("{:.2}", d.as_secs_f64() * 1e3))
        .collect();
    let m = median(runs);
    println!(
        "{label}: {stop} s at 1 kHz: median wall {:.2} ms over {} run(s) [{} ms], \
         real-time factor {:.0}x, {:.0} ns/step; final p = ({:.4}, {:.4}, {:.4})",
        m.as_secs_f64() * 1e3,
        all.len(),
        all.join(", "),
        stop / m.as_secs_f64(),
        m.as_secs_f64() * 1e9 / (stop / STEP),
        p[0],
        p[1],
        p[2],
    );
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument selects nothing here.
    let (stop, runs) = if quick() { (5.0, 1) } else { (60.0, 5) };
    let fmus = Version::ALL.map(|v| {
        (
            Fmu::load(&controller_path(), v),
            Fmu::load(&plant_path(), v),
        )
    });
    let mut walls = [Vec::new(), Vec::new()];
    let mut finals = [[0.0; 3]; 2];
    for _ in 0..runs {
        for (i, (ctl, plant)) in fmus.iter().enumerate() {
            let (w, q) = fmu_run(ctl, plant, stop);
            walls[i].push(w);
            finals[i] = q;
        }
    }
    assert_eq!(finals[0], finals[1], "FMI 3.0 flies as FMI 2.0");
    let ratio = median(walls[1].clone()).as_secs_f64() / median(walls[0].clone()).as_secs_f64();
    let [two, three] = walls;
    report(
        "closed loop via C ABI (2 FMUs, FMI 2.0)",
        stop,
        two,
        finals[0],
    );
    report(
        "closed loop via C ABI (2 FMUs, FMI 3.0)",
        stop,
        three,
        finals[1],
    );
    println!("closed loop via C ABI: FMI 3.0 / FMI 2.0 median wall = {ratio:.3}");
    let mut p = [0.0; 3];
    let mut walls = Vec::new();
    for _ in 0..runs {
        let (w, q) = core_run(stop);
        walls.push(w);
        p = q;
    }
    report(
        "closed loop in-process core (heli::sim::run)",
        stop,
        walls,
        p,
    );
}
