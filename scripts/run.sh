#!/usr/bin/env bash
# The main job: set up, build the FMU and simulate its default scenario through fmpy,
# writing out/default/results.csv and out/default/results.png.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
cargo run --release -p packaging
mkdir -p out/default
.venv/bin/python scripts/simulate_default.py target/fmu/FlappingWing.fmu out/default
