#!/usr/bin/env bash
# The doStep over the flight envelope (docs/performance.md, "Over the flight envelope"): for
# each point of flapping-wing-fmu/examples/envelope.rs (flight speed 0.1 to 8 m/s, wing chords
# 0.05 to 0.16356 m, torque-driven and at prescribed speed 2 to 6 Hz), the callgrind Ir per
# 1 ms doStep ((Ir of 1200 doSteps - Ir of 200) / 1000, as scripts/bench.sh measures; here
# in-process through the FMI layer's Instance, without the C ABI's few Ir), beside the
# example's table: evaluations (in stages, locating), accepted and rejected steps and
# located stall switches per doStep, and the errors of crankAngle and lift after 1 s
# against tolerance 1e-12.
#
#   bash scripts/bench_envelope.sh        # about 10 minutes on 2 cores
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo build --release -q -p flapping-wing-fmu --example envelope
bin=target/release/examples/envelope
ir() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" run "$1" "$2" 2>&1 \
    | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
table=$("$bin" table)
n=$("$bin" points)
base=""
echo "| # | Ir per doStep | x defaults |"
echo "|---|---|---|"
for i in $(seq 0 $((n - 1))); do
    hi=$(ir "$i" 1200); lo=$(ir "$i" 200)
    per=$(awk -v a="$hi" -v b="$lo" 'BEGIN { printf "%.1f", (a - b) / 1000 }')
    [ -n "$base" ] || base=$per
    echo "| $i | $per | $(awk -v a="$per" -v b="$base" 'BEGIN { printf "%.2f", a / b }') |"
done
echo
echo "$table"
