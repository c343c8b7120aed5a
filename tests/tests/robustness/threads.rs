//! Threads: many instances in threads step as a sequential run.

use super::trajectory;
use crate::support::abi::*;

/// The output bits after each step.
type Trajectory = Vec<Vec<u64>>;

/// Instance `k` of an FMU: its own input offset, so that no two agree.
fn threaded_run(fmu: &RawFmu, k: usize) -> Vec<Vec<u64>> {
    let i = fmu.instantiate(&format!("inst{k}"), CS);
    let input = fmu.vrs("input")[0];
    let start = fmu.start(input).unwrap();
    assert_eq!(i.set_real(&[input], &[start + 0.01 * k as f64]), OK);
    assert_eq!(i.setup_experiment(None, 0.0, None), OK);
    assert_eq!(i.enter_initialization_mode(), OK);
    assert_eq!(i.exit_initialization_mode(), OK);
    trajectory(&i, 0, 2000, 1e-3)
}

#[test]
fn many_instances_in_threads_match_a_sequential_run() {
    let fmus = fmus();
    const N: usize = 16;
    let sequential: Vec<Vec<Trajectory>> = fmus
        .iter()
        .map(|(_, f)| (0..N).map(|k| threaded_run(f, k)).collect())
        .collect();
    // 4 threads, each takes every 4th instance of both FMUs, interleaved
    // step by step between its instances of the two FMUs.
    let concurrent: Vec<Vec<(usize, usize, Trajectory)>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..4)
            .map(|t| {
                let fmus = &fmus;
                s.spawn(move || {
                    let mut out = Vec::new();
                    for k in (t..N).step_by(4) {
                        for (j, (_, f)) in fmus.iter().enumerate() {
                            out.push((j, k, threaded_run(f, k)));
                        }
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut n = 0;
    for (j, k, traj) in concurrent.into_iter().flatten() {
        assert_eq!(traj, sequential[j][k], "{} instance {k}", fmus[j].0);
        n += 1;
    }
    assert_eq!(n, fmus.len() * N);
    // One model under both ABIs: FMI 3.0 steps exactly as FMI 2.0.
    let half = fmus.len() / 2;
    for j in 0..half {
        assert_eq!(
            sequential[j],
            sequential[j + half],
            "{} FMI 2.0 vs 3.0",
            fmus[j].0
        );
    }
    // Distinct inputs gave distinct trajectories (the test would see a mixup).
    assert_ne!(sequential[0][0], sequential[0][1]);
    println!("threads: {n} instances (both FMUs, both ABIs) x 2000 steps in 4 threads, bit-identical to sequential");
}
