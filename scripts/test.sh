#!/usr/bin/env bash
# The one test command: formatting, lints, every Rust test, the FMU build for every platform
# (x86_64-linux, x86_64-windows, aarch64-linux) and the pytest suite that drives the packaged
# FMUs through fmpy and, on the three platforms, through the C hosts (Windows under wine,
# aarch64 under qemu). Exits non-zero on any failure. Prints each step's wall time.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
start=$SECONDS
last=$SECONDS
took() { echo "   ($(( SECONDS - last )) s; $(( SECONDS - start )) s in all)"; last=$SECONDS; }

bash scripts/setup.sh
echo "== the cross toolchains (scripts/setup-cross.sh)"
bash scripts/setup-cross.sh
took

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
took
echo "== build the FMUs for every platform"
cargo run --release -p packaging -- --platforms all
took
echo "== build the compiled co-simulation master (flapping-campaign runs target/release/cosim-master)"
cargo build --release -q -p cosim-master
took
echo "== build the design CLI (the co-simulation tests run it; building it inside a test's timeout is fragile)"
cargo build --release -q -p flapping-design
took
echo "== valgrind memcheck of a C host session (about a minute)"
bash scripts/memcheck.sh
took
echo "== cargo test"
FMU_REQUIRED=1 cargo test --workspace
took
echo "== pytest"
# pytest exits 5 when it collects no test: that is a failure here too.
PLATFORMS_REQUIRED=1 .venv/bin/python -m pytest tests -q
took
