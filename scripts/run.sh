#!/usr/bin/env bash
# The main job: set up, build the FMUs (and the campaigns' compiled master) and simulate the
# default scenario through fmpy, writing out/default/results.csv and out/default/results.png.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

bash scripts/setup.sh
cargo run --release -p packaging
# The compiled co-simulation master the campaigns run (README, "Parameter campaigns on Dask").
cargo build --release -q -p cosim-master
mkdir -p out/default
.venv/bin/python scripts/simulate_default.py target/fmu/FlappingWing.fmu out/default
