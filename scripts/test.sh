#!/usr/bin/env bash
# All the tests: formatting and lints, the FMUs built and packaged, the Rust
# tests (core, FMI layer, FMU crates, importer, the win64 binaries under Wine
# against the linux64 ones, the aarch64-linux ones under QEMU against x86-64) and the Python tests (runner, fmpy, SSP in fmpy
# and libcosim, Model Exchange against Co-Simulation).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo fmt --all -- --check
python3 scripts/tanh.py --check
python3 scripts/import_cycles.py
cargo clippy --workspace --all-targets -- -D warnings
# The controller firmware's own workspace (the Cortex-M7 target): formatted,
# linted, built with its test boards; the PIL host's Rust side beside it.
(cd heli-firmware && cargo fmt -- --check && cargo clippy --release --all-targets -- -D warnings)
scripts/build-firmware.sh
cargo run --release -p build-fmu
cargo build --release -p heli-sim
if [ "${HELI_FMU_WINDOWS:-1}" != 0 ]; then
  # The crates with code of their own for Windows, linted for it (release:
  # the host's build scripts, bindgen above all, are built already); the
  # test master whose win64 build tests/tests/win64_vs_linux64.rs flies
  # under Wine; and the robustness suite (FMI 2.0 and 3.0) on the packaged
  # win64 DLLs.
  scripts/cargo-win64.sh clippy --release -p fmi-master -p tests --all-targets -- -D warnings
  scripts/cargo-win64.sh build --release -p tests --bin archive-master
  scripts/cargo-win64.sh test --release -p tests --test robustness
else
  echo "test: HELI_FMU_WINDOWS=0: no win64 build, nothing run under Wine; its tests show as ignored/skipped (CI=true: they fail)"
fi
# AArch64 Linux under QEMU: the test master whose aarch64 build tests/tests/aarch64_vs_x86_64.rs flies
# under qemu-aarch64 against the x86-64 one, and the robustness suite (both
# ABIs) on the packaged aarch64-linux binaries. The macOS binaries are built
# and checked by build-fmu above only (no Mac here).
if [ -z "${HELI_FMU_PLATFORMS:-}" ] || [[ ",${HELI_FMU_PLATFORMS// /}," == *",aarch64-linux,"* ]]; then
  scripts/cargo-aarch64.sh build --release -p tests --bin archive-master
  scripts/cargo-aarch64.sh test --release -p tests --test robustness
else
  echo "test: HELI_FMU_PLATFORMS without aarch64-linux: nothing run under QEMU"
fi
cargo test --workspace
.venv/bin/ruff check --config runner/pyproject.toml runner tests/python benches scripts
.venv/bin/mypy --config-file runner/pyproject.toml runner/src/heli_cosim runner/tests tests/python benches/*.py scripts/*.py
.venv/bin/python -m pytest -q runner/tests
.venv/bin/python -m pytest -q tests/python
# A bounded fuzz pass over both FMUs' C ABI (cargo-fuzz/libFuzzer on the
# stable toolchain; new inputs go to /tmp, the checked-in corpus is read only).
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked
(cd fuzz && for t in controller plant; do
  mkdir -p "/tmp/heli-fuzz-$t"
  RUSTC_BOOTSTRAP=1 cargo fuzz run "$t" "/tmp/heli-fuzz-$t" "corpus/$t" -- \
    -runs=20000 -max_len=4096 -timeout=10
done)
# Benchmarks in quick mode so they never rot (figures, no timing assertions).
BENCH_QUICK=1 cargo bench -p benches
.venv/bin/python benches/cosim_loop.py --quick
.venv/bin/python benches/fmpy_trim.py --runs 1
.venv/bin/python benches/campaign.py --quick
.venv/bin/python benches/pil.py --quick
