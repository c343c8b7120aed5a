#!/usr/bin/env bash
# All the tests: formatting and lints, the FMUs built and packaged, the Rust
# tests (core, FMI layer, FMU crates, importer) and the Python tests (runner,
# fmpy, SSP in fmpy and libcosim, Model Exchange against Co-Simulation).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo fmt --all -- --check
cargo clippy --workspace --all-targets -- -D warnings
cargo run --release -p build-fmu
cargo build --release -p heli
cargo test --workspace
.venv/bin/python -m pytest -q runner/tests
.venv/bin/python -m pytest -q tests/python
# Benchmarks in quick mode so they never rot (figures, no timing assertions).
BENCH_QUICK=1 cargo bench -p heli-benches
.venv/bin/python benches/fmpy_closed_loop.py --runs 1 --stop-time 5
