#!/usr/bin/env bash
# Install what a fresh machine (Rust toolchain + Python only) lacks:
# libclang for fmi-sys's bindgen; for the win64 binaries the Rust target
# x86_64-pc-windows-gnu, MinGW-w64 to link it and Wine to test it (not with
# HELI_FMU_WINDOWS=0); for AArch64 Linux the Rust target, Debian's cross GCC
# and glibc and QEMU to test it; for macOS the two Rust targets and zig with
# cargo-zigbuild (PyPI, in .venv) to build them (each platform unless
# HELI_FMU_PLATFORMS leaves it out); for the controller firmware the Rust
# target thumbv7em-none-eabihf and qemu-system-arm; and a Python virtual environment (.venv)
# with fmpy, libcosimpy, the runner and its native master (heli-cosim-native,
# built from this workspace by maturin); Chromium for the report tests.
# Idempotent, and quiet where nothing is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# Debian packages, as root or through sudo.
apt_install() {
  local sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$@" >/dev/null
}

if ! ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1 && ! ldconfig -p 2>/dev/null | grep -qE 'libclang(-[0-9.]+)?\.so'; then
  echo "setup: installing libclang-dev (bindgen needs it)"
  apt_install libclang-dev
fi

if [ "${HELI_FMU_WINDOWS:-1}" != 0 ]; then
  windows_target=x86_64-pc-windows-gnu
  if ! rustup target list --installed | grep -qx "$windows_target"; then
    echo "setup: adding the Rust target $windows_target (the win64 binaries)"
    rustup --quiet target add "$windows_target"
  fi
  packages=()
  command -v x86_64-w64-mingw32-gcc >/dev/null || packages+=(gcc-mingw-w64-x86-64)
  # Debian's wine runs 64-bit programs through wine64.
  command -v wine >/dev/null && [ -x /usr/lib/wine/wine64 ] || packages+=(wine wine64)
  if [ ${#packages[@]} -gt 0 ]; then
    echo "setup: installing ${packages[*]} (to link the win64 binaries and test them under Wine)"
    apt_install "${packages[@]}"
  fi
fi

# Is the platform $1 (an FMI 3.0 tuple) asked for? HELI_FMU_PLATFORMS, as
# build-fmu reads it; unset: every platform.
wants() {
  [ -z "${HELI_FMU_PLATFORMS:-}" ] || [[ ",${HELI_FMU_PLATFORMS// /}," == *",$1,"* ]]
}

rust_targets=()
wants aarch64-linux && rust_targets+=(aarch64-unknown-linux-gnu)
wants x86_64-darwin && rust_targets+=(x86_64-apple-darwin)
wants aarch64-darwin && rust_targets+=(aarch64-apple-darwin)
for target in "${rust_targets[@]}"; do
  if ! rustup target list --installed | grep -qx "$target"; then
    echo "setup: adding the Rust target $target"
    rustup --quiet target add "$target"
  fi
done
if wants aarch64-linux; then
  packages=()
  command -v aarch64-linux-gnu-gcc >/dev/null || packages+=(gcc-aarch64-linux-gnu)
  [ -e /usr/aarch64-linux-gnu/lib/libc.so ] || packages+=(libc6-dev-arm64-cross)
  command -v qemu-aarch64 >/dev/null || packages+=(qemu-user)
  if [ ${#packages[@]} -gt 0 ]; then
    echo "setup: installing ${packages[*]} (to link the aarch64-linux binaries and test them under QEMU)"
    apt_install "${packages[@]}"
  fi
fi

# The controller as firmware (heli-firmware/): the Rust target of the
# Cortex-M7 and QEMU's system emulator of its board (MPS2 AN500), which
# heli-pil flies processor-in-the-loop.
firmware_target=thumbv7em-none-eabihf
if ! rustup target list --installed | grep -qx "$firmware_target"; then
  echo "setup: adding the Rust target $firmware_target (the controller firmware)"
  rustup --quiet target add "$firmware_target"
fi
if ! command -v qemu-system-arm >/dev/null; then
  echo "setup: installing qemu-system-arm (the firmware's board, for heli-pil)"
  apt_install --no-install-recommends qemu-system-arm
fi

# Debian's python3 has no ensurepip (so no venv) without python3-venv; the
# fuzz targets compile libFuzzer's C++; the report tests look at report.html
# in headless Chromium.
packages=()
python3 -c 'import ensurepip' 2>/dev/null || packages+=("python3-venv")
command -v c++ >/dev/null || packages+=(g++)
command -v chromium >/dev/null || packages+=(chromium)
if [ ${#packages[@]} -gt 0 ]; then
  echo "setup: installing ${packages[*]}"
  apt_install "${packages[@]}"
fi
if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv"
  python3 -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e 'runner[test]' libcosimpy maturin==1.16.0
# The native master, a Python extension built from heli-cosim-native/ (cargo
# finds nothing to rebuild when it is current); maturin's build backend runs
# the maturin of .venv/bin.
PATH="$PWD/.venv/bin:$PATH" .venv/bin/python -m pip install -q --no-build-isolation ./heli-cosim-native
if wants x86_64-darwin || wants aarch64-darwin; then
  # zig compiles fmi-sys's C shim for macOS and provides libSystem's stub;
  # the versions build-fmu's macOS builds were checked with.
  .venv/bin/python -m pip install -q ziglang==0.17.1 cargo-zigbuild==0.24.1
fi
echo "setup: ok ($(.venv/bin/python -c 'import fmpy, heli_cosim_native; print("fmpy", fmpy.__version__, "+ heli_cosim_native")'))"
