#!/usr/bin/env bash
# The one test command: formatting, lints, every Rust test, the FMU build and the pytest
# suite that drives the packaged FMU through fmpy. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh

echo "== cargo fmt --check"
cargo fmt --all --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== build the FMU"
cargo run --release -p packaging
echo "== build the compiled co-simulation master (flapping-campaign runs target/release/cosim-master)"
cargo build --release -q -p cosim-master
echo "== build the design CLI (the co-simulation tests run it; building it inside a test's timeout is fragile)"
cargo build --release -q -p flapping-design
echo "== valgrind memcheck of a C host session (about a minute)"
bash scripts/memcheck.sh
echo "== cargo test"
FMU_REQUIRED=1 cargo test --workspace
echo "== pytest"
# pytest exits 5 when it collects no test: that is a failure here too.
.venv/bin/python -m pytest tests -q
