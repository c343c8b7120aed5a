//! Two builds of the FMUs in one process, the default experiment flown by
//! both at once in alternating slices of 250 steps: on a shared machine whose
//! speed drifts over seconds, both see the same drift, so their ratio holds
//! where two separate runs minutes apart do not.
//!
//! `HELI_AB_BASE=<dir>` names the baseline build's directory (its
//! `libheli_controller.so`, `libheli_plant.so`), `HELI_AB_BASE_XML=<dir>`
//! its `modelDescription/` if the interface has changed since; the candidate is
//! `HELI_LIB_DIR` (default `target/release`). Without `HELI_AB_BASE` the
//! build is compared with itself, which measures the method's own spread.
//! Prints the per-run medians and the candidate/baseline ratio: of the total
//! times, and the median and quartiles over all slice pairs.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use benches::{controller_path, lib_dir, plant_path, quick, ClosedLoop, Fmu, Version, STEP};

const SLICE: u64 = 250;

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

fn main() {
    let (stop, runs) = if quick() { (5.0, 1) } else { (60.0, 5) };
    let base_dir = std::env::var_os("HELI_AB_BASE").map_or_else(lib_dir, PathBuf::from);
    // Each build described by its own modelDescription XML, so that nothing
    // but the fmi2 functions is called in either binary: the candidate's is
    // the checked-in one, the baseline's that of its checkout
    // (`HELI_AB_BASE_XML`, default the checked-in one).
    let checked_in = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription");
    let base_xml =
        std::env::var_os("HELI_AB_BASE_XML").map_or_else(|| checked_in.clone(), PathBuf::from);
    let load = |lib: PathBuf, dir: &Path, name: &str| {
        let path = dir.join(format!("{name}.xml"));
        let xml =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Fmu::load_with_model_description(&lib, Version::Fmi2, &xml)
    };
    let cand_first = std::env::var_os("HELI_AB_CAND_FIRST").is_some();
    let load_base = || {
        (
            load(
                base_dir.join("libheli_controller.so"),
                &base_xml,
                "HeliController",
            ),
            load(base_dir.join("libheli_plant.so"), &base_xml, "HeliPlant"),
        )
    };
    let load_cand = || {
        (
            load(controller_path(), &checked_in, "HeliController"),
            load(plant_path(), &checked_in, "HeliPlant"),
        )
    };
    let (base, cand) = if cand_first {
        let c = load_cand();
        (load_base(), c)
    } else {
        let b = load_base();
        (b, load_cand())
    };
    let n = (stop / STEP).round() as u64;
    let mut totals = [Vec::new(), Vec::new()];
    let mut slice_ratios = Vec::new();
    let mut ends = [[0.0; 3]; 2];
    for run in 0..runs {
        let mut loops = [
            ClosedLoop::new(&base.0, &base.1, stop),
            ClosedLoop::new(&cand.0, &cand.1, stop),
        ];
        let mut total = [Duration::ZERO; 2];
        let mut slice = 0;
        while loops[0].k < n {
            let len = SLICE.min(n - loops[0].k);
            let mut took = [Duration::ZERO; 2];
            // Alternate which goes first, so neither always runs on the
            // other's caches.
            for i in [(slice + run) % 2, (slice + run + 1) % 2] {
                let start = Instant::now();
                loops[i].steps(len);
                took[i] = start.elapsed();
            }
            slice_ratios.push(took[1].as_secs_f64() / took[0].as_secs_f64());
            total[0] += took[0];
            total[1] += took[1];
            slice += 1;
        }
        for i in 0..2 {
            totals[i].push(total[i]);
            ends[i] = loops[i].position();
        }
    }
    let ratio_of_totals = totals[1].iter().sum::<Duration>().as_secs_f64()
        / totals[0].iter().sum::<Duration>().as_secs_f64();
    slice_ratios.sort_by(f64::total_cmp);
    for (name, i, dir) in [
        ("baseline", 0, base_dir.clone()),
        ("candidate", 1, lib_dir()),
    ] {
        let mut t: Vec<f64> = totals[i].iter().map(|d| d.as_secs_f64() * 1e3).collect();
        t.sort_by(f64::total_cmp);
        println!(
            "{name} ({}): {stop} s at 1 kHz, median {:.2} ms over {runs} run(s), final p = ({:.4}, {:.4}, {:.4})",
            dir.display(),
            t[t.len() / 2],
            ends[i][0],
            ends[i][1],
            ends[i][2],
        );
    }
    println!(
        "candidate/baseline: {ratio_of_totals:.4} of the totals; over {} slice pairs median {:.4} [quartiles {:.4}, {:.4}]",
        slice_ratios.len(),
        quantile(&slice_ratios, 0.5),
        quantile(&slice_ratios, 0.25),
        quantile(&slice_ratios, 0.75),
    );
}
