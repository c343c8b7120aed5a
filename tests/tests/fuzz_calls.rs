//! Deterministic random call sequences (own xorshift PRNG, no libFuzzer)
//! against both real FMU binaries through their C ABI, with the interpreter
//! of `fmi_master::fuzz` (the same one the cargo-fuzz targets in
//! `fuzz/` use). A short pass runs with the tests; a long one with
//! `HELI_FUZZ_INPUTS=200000 cargo test --release -p tests --test fuzz_calls -- --nocapture`.

mod support;

use fmi_master::fuzz;

struct XorShift(u64);

impl XorShift {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

#[test]
fn random_call_sequences_never_crash_or_leak_nan() {
    let inputs: u64 = std::env::var("HELI_FUZZ_INPUTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let seed: u64 = std::env::var("HELI_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5eed_f00d_dead_beef);
    // The interpreter speaks FMI 2.0 (its status and event-info calls).
    let fmi2 = support::abi::Version::Fmi2;
    for (id, fmu) in [
        ("heli_controller", support::abi::controller(fmi2)),
        ("heli_plant", support::abi::plant(fmi2)),
    ] {
        let mut rng = XorShift(seed);
        let mut total = fuzz::Stats::default();
        let mut data = Vec::new();
        let t = std::time::Instant::now();
        for _ in 0..inputs {
            let len = 16 + rng.next() as usize % 2048;
            data.clear();
            data.extend((0..len).map(|_| rng.next() as u8));
            let s = fuzz::run(&fmu, &data);
            total.calls += s.calls;
            total.ok += s.ok;
            total.errors += s.errors;
            total.other += s.other;
        }
        println!(
            "{id}: {inputs} random inputs, {} fmi2 calls ({} OK, {} fmi2Error, {} other) in {:.1} s",
            total.calls,
            total.ok,
            total.errors,
            total.other,
            t.elapsed().as_secs_f64()
        );
        assert!(total.ok > 0 && total.errors > 0);
    }
}
