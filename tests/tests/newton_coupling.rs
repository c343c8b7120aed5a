//! The packaged pair coupled by Newton's method on every step, as an
//! iterating master does (`tests::newton`): the default experiment 0–60 s at
//! 1 ms, every FMI call answered OK (the difference quotients move R off
//! SO(3)), each step iterated to its residual, and the path within the
//! tolerance 5 cm + 3 % of ‖p_e‖ of the continuous loop (both FMUs in Model
//! Exchange, RK4 at 0.25 ms) at the 15 probe times of the runner's oracle.

mod support;

use fmi_master::raw::{CS, ME};
use support::importer::fmu_path;
use tests::closed_loop::{model_exchange, Pair};
use tests::newton::Newton;
use tests::trajectory::Trajectory;

/// The row of `t` (the recorded grid point nearest it) and the named columns' values.
fn at(run: &Trajectory, t: f64, columns: &[&str]) -> Vec<f64> {
    let row = run
        .rows
        .iter()
        .min_by(|a, b| (a[0] - t).abs().total_cmp(&(b[0] - t).abs()))
        .expect("rows");
    assert!((row[0] - t).abs() < 1e-9, "no row at {t}");
    columns
        .iter()
        .map(|c| row[run.names.iter().position(|n| n == c).expect(c)])
        .collect()
}

#[test]
fn the_newton_coupled_pair_flies_the_default_experiment_within_the_tolerance() {
    let (controller, plant) = (fmu_path("HeliController"), fmu_path("HeliPlant"));
    let pair = Pair::load(&controller, &plant, CS).unwrap();
    let mut newton = Newton::new(&pair, 0.0, 60.0, 1e-3).unwrap();
    let mut run = newton.trajectory();
    newton
        .run(60_000, &mut run)
        .unwrap_or_else(|e| panic!("{e}"));
    let it = newton.iterations;
    eprintln!(
        "{} steps, {:.2} residual evaluations a step (at most {}), largest converged residual {:.1e}",
        it.steps,
        it.evaluations as f64 / it.steps as f64,
        it.most,
        it.largest_residual
    );
    assert_eq!(it.steps, 60_000);

    let me = Pair::load(&controller, &plant, ME).unwrap();
    let reference = model_exchange(&me, 0.0, 60.0, 2.5e-4).unwrap();
    let position = ["plant.p_x", "plant.p_y", "plant.p_z"];
    let tracking = ["controller.p_e_x", "controller.p_e_y", "controller.p_e_z"];
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut worst: (f64, f64) = (0.0, 0.0);
    for t in (0..15).map(|k| 3.0 + 4.0 * k as f64) {
        let (p, p_ref) = (at(&run, t, &position), at(&reference, t, &position));
        let d: Vec<f64> = p.iter().zip(&p_ref).map(|(a, b)| a - b).collect();
        let share = norm(&d) / (0.05 + 0.03 * norm(&at(&reference, t, &tracking)));
        if share > worst.0 {
            worst = (share, t);
        }
    }
    eprintln!(
        "worst share of the tolerance {:.2} at {} s",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1.0, "{worst:?}");
}
