#!/usr/bin/env bash
# What heli-pil needs beside dist/: the controller firmware and the two
# faulty test boards (heli-firmware/, its own workspace, for the Cortex-M7
# target), the QEMU plugin that counts the board's instructions per step, and
# pil-params (both host crates of this workspace, outside its default members).
# Arguments go to both cargo builds (e.g. --quiet).
set -euo pipefail
cd "$(dirname "$0")/.."
(cd heli-firmware && cargo build --release --bins --examples "$@")
cargo build --release -p pil-params -p pil-insn-count "$@"
