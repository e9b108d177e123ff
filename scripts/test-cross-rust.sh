#!/usr/bin/env bash
# The Rust unit tests of the FMI layer, the solver and the physics (fmi-export, ode-solver,
# flapping-wing) built for x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu and run under
# wine and qemu-aarch64 through cargo's target runner (docs/platforms.md). Outside CI: it
# builds std twice more (test profile), about 10 minutes on an idle 2-core machine. Needs
# scripts/setup-cross.sh. (The FMU crates' tests need the `fmi` crate's bindgen and criterion
# for the target: not cross-built.)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup-cross.sh
export RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc
export CARGO_TARGET_X86_64_PC_WINDOWS_GNU_RUNNER="$PWD/tests/c_host/wine/runner.sh"
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_LINKER=aarch64-linux-gnu-gcc
export CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER="qemu-aarch64 -L /usr/aarch64-linux-gnu"
mkdir -p target/wine
env -u RUSTUP_TOOLCHAIN /usr/bin/cargo test --locked -p fmi-export -p ode-solver -p flapping-wing --lib \
    --target x86_64-pc-windows-gnu --target aarch64-unknown-linux-gnu \
    -Zbuild-std=std,panic_unwind,panic_abort --target-dir target/cross-test
