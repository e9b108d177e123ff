#!/usr/bin/env bash
# The long hostile-host run (outside CI): for each FMU, SEQUENCES random call sequences
# (default 100000, half co-simulation, half model exchange; half of any calls, half guided,
# mostly of calls the table allows) in child processes checked against the FMI 2.0.4 state
# table, and as many FMI 3.0 sequences against the FMI 3.0 table (FMI 3.0.2, read table by
# table), with a per-call limit of 1 s; the bad-input table with
# the slowest call of each case; a soak of SOAK simulated seconds (default 3600) at 1 ms
# steps with every output finite and the energy balance reported; 8 threads against a
# serial run; and the valgrind memcheck of scripts/memcheck.sh.
#
#   bash scripts/hostile.sh                 # the full run (about an hour on 2 cores)
#   SEQUENCES=20000 SOAK=600 bash scripts/hostile.sh   # a shorter one
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
SEQUENCES=${SEQUENCES:-100000}
SOAK=${SOAK:-3600}
cargo run --release -p packaging >/dev/null
# One example binary per FMU, each in its binding crate.
cargo build --release --example hostile_vehicle -p flapping-wing-fmu
cargo build --release --example hostile_drive -p dc-motor-drive-fmu
for r in hostile_vehicle hostile_drive; do
    bin=target/release/examples/$r
    "$bin" worst
    "$bin" sequences "$SEQUENCES" 40
    "$bin" sequences3 "$SEQUENCES" 40
    "$bin" threads 2000 0.001
    "$bin" soak "$SOAK" 0.001
done
bash scripts/memcheck.sh
echo "hostile.sh: done"
