//! One untimed run of the benchmarks' closed loop (`closed_loop`,
//! `closed_loop_ab`: FMI 2.0, 1 kHz, the libraries in `HELI_LIB_DIR`), for
//! counting instructions a step under callgrind:
//!
//! ```sh
//! cargo build --release -p benches --example closed_loop_count
//! valgrind --tool=callgrind --toggle-collect=fmi2GetReal --toggle-collect=fmi2SetReal \
//!     --toggle-collect=fmi2DoStep target/release/examples/closed_loop_count [--stop 60]
//! ```
//!
//! The count collected, over the steps printed, is what the FMUs cost a
//! step (both FMUs' GetReal, SetReal and DoStep, nothing of the master).
//! `--hash` reads the plant's position after every step as well and prints
//! an FNV-1a hash of the bits of all of them: two builds that print the
//! same hash flew the same trajectory.

use benches::{arg, controller_path, plant_path, ClosedLoop, Fmu, Version, STEP};
use fmi_core::hash::{fnv1a64, FNV_OFFSET};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let stop: f64 = arg(&args, "--stop", "60")
        .parse()
        .expect("--stop <seconds>");
    let controller = Fmu::load(&controller_path(), Version::Fmi2);
    let plant = Fmu::load(&plant_path(), Version::Fmi2);
    let mut lp = ClosedLoop::new(&controller, &plant, stop);
    let n = (stop / STEP).round() as u64;
    if args.iter().any(|a| a == "--hash") {
        let mut hash = FNV_OFFSET;
        for _ in 0..n {
            lp.steps(1);
            for x in lp.position() {
                hash = fnv1a64(hash, &x.to_bits().to_le_bytes());
            }
        }
        println!("{n} steps, positions hash {hash:016x}");
    } else {
        lp.steps(n);
    }
    let p = lp.position();
    println!(
        "{n} steps, final p = ({:.4}, {:.4}, {:.4})",
        p[0], p[1], p[2]
    );
}
