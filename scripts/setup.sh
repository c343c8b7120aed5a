#!/usr/bin/env bash
# Install what a fresh machine (Rust toolchain + Python only) lacks:
# libclang for fmi-sys's bindgen, and a Python virtual environment (.venv)
# with fmpy, libcosimpy and the runner. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1 && ! ldconfig -p 2>/dev/null | grep -qE 'libclang(-[0-9.]+)?\.so'; then
  echo "setup: installing libclang-dev (bindgen needs it)"
  SUDO=""
  [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libclang-dev >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e 'runner[test]' libcosimpy
echo "setup: ok ($(.venv/bin/python -c 'import fmpy; print("fmpy", fmpy.__version__)'))"
