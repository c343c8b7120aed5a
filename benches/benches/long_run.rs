//! One simulated hour of the closed loop at 1 ms through the C ABI of both
//! real FMUs (plant mass_drop_fraction = 0, controller reference = 2: hover
//! at p_hover, which stays bounded forever): prints how far R strays from
//! orthonormal, the resident memory after 10 s and at the end, and the
//! distance to the hover point; panics if R strays beyond 1e-12, the memory
//! grows by more than 256 KiB or the hover drifts beyond 1 m.
//!
//! cargo bench -p benches --bench long_run       (BENCH_QUICK=1: one simulated minute)

use benches::{controller_path, plant_path, quick};
use fmi_master::raw::{RawFmu, Version, CS, OK};

/// Resident set size in bytes (/proc/self/statm, field 2, in pages).
fn rss() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = s.split_whitespace().nth(1).unwrap().parse().unwrap();
    pages * 4096
}

/// max |(RᵀR − I)_ij| of the row-major R.
fn orthonormality_error(r: &[f64]) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let dot: f64 = (0..3).map(|k| r[3 * k + i] * r[3 * k + j]).sum();
            e = e.max((dot - if i == j { 1.0 } else { 0.0 }).abs());
        }
    }
    e
}

fn main() {
    let load = |path: std::path::PathBuf| {
        RawFmu::load(&path, Version::Fmi2)
            .unwrap_or_else(|e| panic!("{e} (build it first: cargo run --release -p build-fmu)"))
    };
    let (c, p) = (load(controller_path()), load(plant_path()));
    let stop = if quick() { 60.0 } else { 3600.0 };
    let ci = c.instantiate("controller", CS);
    let pi = p.instantiate("plant", CS);
    assert_eq!(ci.set_integer(&[c.vr("reference")], &[2]), OK);
    assert_eq!(pi.set_real(&[p.vr("mass_drop_fraction")], &[0.0]), OK);
    for i in [&ci, &pi] {
        assert_eq!(i.setup_experiment(None, 0.0, Some(stop)), OK);
        assert_eq!(i.enter_initialization_mode(), OK);
        assert_eq!(i.exit_initialization_mode(), OK);
    }
    let meas_out: Vec<u32> = (200..218).collect();
    let meas_in: Vec<u32> = (100..118).collect();
    let cmd_out: Vec<u32> = (200..204).collect();
    let cmd_in: Vec<u32> = (100..104).collect();
    let r_vrs: Vec<u32> = (206..215).collect();
    let (mut meas, mut cmd, mut r) = ([0.0; 18], [0.0; 4], [0.0; 9]);
    let h = 1e-3;
    let steps = (stop / h).round() as usize;
    let (mut worst, mut rss_warm) = (0.0f64, 0);
    let t0 = std::time::Instant::now();
    for k in 0..steps {
        assert_eq!(pi.get_real(&meas_out, &mut meas), OK);
        assert_eq!(ci.set_real(&meas_in, &meas), OK);
        assert_eq!(ci.get_real(&cmd_out, &mut cmd), OK);
        assert_eq!(pi.set_real(&cmd_in, &cmd), OK);
        let t = k as f64 * h;
        assert_eq!(ci.do_step(t, h), OK, "t = {t}: {:?}", ci.log.all());
        assert_eq!(pi.do_step(t, h), OK, "t = {t}: {:?}", pi.log.all());
        if k % 1000 == 0 {
            assert_eq!(pi.get_real(&r_vrs, &mut r), OK);
            worst = worst.max(orthonormality_error(&r));
            assert!(worst < 1e-12, "t = {t}: ||RᵀR − I|| = {worst:e}");
        }
        if k == 10_000 {
            rss_warm = rss();
        }
    }
    let rss_end = rss();
    assert_eq!(pi.get_real(&meas_out, &mut meas), OK);
    let hover = [0.0, 0.0, 10.0];
    let dist = (0..3)
        .map(|i| (meas[i] - hover[i]).powi(2))
        .sum::<f64>()
        .sqrt();
    println!(
        "long run: {steps} steps ({stop} s) in {:.1} s; max |RᵀR − I| = {worst:.3e}; \
         RSS after 10 s {} KiB, after {stop} s {} KiB (growth {} KiB); distance to hover {dist:.2e} m",
        t0.elapsed().as_secs_f64(),
        rss_warm / 1024,
        rss_end / 1024,
        (rss_end as i64 - rss_warm as i64) / 1024
    );
    assert!(
        rss_end <= rss_warm + 256 * 1024,
        "memory grew by {} bytes",
        rss_end - rss_warm
    );
    assert!(dist < 1.0, "the hover did not stay bounded: {dist} m");
}
