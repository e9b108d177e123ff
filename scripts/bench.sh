#!/usr/bin/env bash
# Cost of one fmi2DoStep of the packaged FlappingWing FMU (issue 8), and of one fmi3DoStep of
# the FMI 3.0 FMU (the same binary), measured the robust way: tests/c_host/bench_host.c (one
# host, the standard its first argument) dlopens the FMU's binary and runs N doSteps of 1 ms; valgrind
# counts instructions (callgrind) and heap allocations (memcheck) for N = 1200 and N = 200,
# and the difference / 1000 is the cost of one doStep (instantiation and initialisation
# cancel). Wall-clock us per doStep and the real-time factor come from a native run.
#
#   bash scripts/bench.sh            # build the FMU, then measure
#   NO_BUILD=1 bash scripts/bench.sh # measure target/fmu/FlappingWing.fmu as it is
#   STRIPS="5 20 80" bash scripts/bench.sh   # also the strips scaling (wall clock and Ir)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

[ -n "${NO_BUILD:-}" ] || cargo run --release -p packaging >/dev/null
out=target/bench
rm -rf "$out/FlappingWing" && mkdir -p "$out/FlappingWing"
(cd "$out/FlappingWing" && unzip -q ../../fmu/FlappingWing.fmu)
md="$out/FlappingWing/modelDescription.xml"
so="$out/FlappingWing/binaries/linux64/FlappingWing.so"
guid=$(sed -n 's/.*guid="\([^"]*\)".*/\1/p' "$md" | head -1)
vr_of() { grep -o "name=\"$1\" valueReference=\"[0-9]*\"" "$md" | head -1 | sed 's/.*valueReference="\([0-9]*\)"/\1/'; }
gcc -O2 -Wall -Wextra -o "$out/bench_host" tests/c_host/bench_host.c -ldl -lm \
    -DVR_CRANK_ANGLE="$(vr_of crankAngle)" -DVR_CRANK_WORK="$(vr_of crankWork)" \
    -DVR_LIFT="$(vr_of lift)" -DVR_CRANK_TORQUE="$(vr_of crankTorque)"
host="$out/bench_host"

ir() { # total Ir of one run: ir <steps> <prescribed> [strips] [read_lift] [vary_torque]
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$host" 2 "$so" "$guid" "$1" 1e-3 "$2" "${3:-0}" "${4:-0}" "${5:-0}" 2>&1 \
        | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
allocs() { # heap allocations of one run
    valgrind --tool=memcheck "$host" 2 "$so" "$guid" "$1" 1e-3 "$2" "${3:-0}" "${4:-0}" "${5:-0}" 2>&1 \
        | sed -n 's/.*total heap usage: \([0-9,]*\) allocs.*/\1/p' | tr -d ,
}
per_step() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", (a - b) / 1000 }'; }

for p in 0 1; do
    mode=$([ "$p" = 1 ] && echo "prescribed speed" || echo "torque-driven")
    i_hi=$(ir 1200 "$p"); i_lo=$(ir 200 "$p")
    a_hi=$(allocs 1200 "$p"); a_lo=$(allocs 200 "$p")
    wall=$("$host" 2 "$so" "$guid" 20000 1e-3 "$p")
    us=$(echo "$wall" | sed -n 's/.*us_per_step \([0-9.]*\).*/\1/p')
    rtf=$(echo "$wall" | sed -n 's/.*realtime_factor \([0-9.]*\).*/\1/p')
    echo "$mode: $(per_step "$i_hi" "$i_lo") Ir/doStep, $(per_step "$a_hi" "$a_lo") allocations/doStep, $us us/doStep, ${rtf}x real time (20000 steps of 1 ms)"
done

# As a host that reads the outputs after every doStep (fmpy simulate_fmu records each step).
for p in 0 1; do
    mode=$([ "$p" = 1 ] && echo "prescribed speed" || echo "torque-driven")
    i_hi=$(ir 1200 "$p" 0 1); i_lo=$(ir 200 "$p" 0 1)
    a_hi=$(allocs 1200 "$p" 0 1); a_lo=$(allocs 200 "$p" 0 1)
    echo "$mode, lift read after every doStep: $(per_step "$i_hi" "$i_lo") Ir/doStep, $(per_step "$a_hi" "$a_lo") allocations/doStep"
done

# As a host coupling a motor model: a new crankTorque before every doStep, lift read after it.
i_hi=$(ir 1200 0 0 1 1); i_lo=$(ir 200 0 0 1 1)
a_hi=$(allocs 1200 0 0 1 1); a_lo=$(allocs 200 0 0 1 1)
echo "torque-driven, crankTorque set before and lift read after every doStep: $(per_step "$i_hi" "$i_lo") Ir/doStep, $(per_step "$a_hi" "$a_lo") allocations/doStep"

# At prescribed speed the steps come from a table of one revolution's integrals, built on
# demand (flapping-wing-fmu/src/stepping.rs): one revolution at the default 3.5 Hz is 286
# doSteps of 1 ms, so 1200 - 200 above holds 30 % of the table's cost. Apart: the first
# 300 doSteps (the table, from the instance after initialisation: 300 vs 0 doSteps) and
# those after (1300 vs 300).
i_0=$(ir 0 1); i_300=$(ir 300 1); i_1300=$(ir 1300 1)
a_300=$(allocs 300 1); a_1300=$(allocs 1300 1)
echo "prescribed speed, the first 300 doSteps (one revolution's table): $(awk -v a="$i_300" -v b="$i_0" 'BEGIN { printf "%.1f", (a - b) / 300 }') Ir/doStep; after them: $(per_step "$i_1300" "$i_300") Ir/doStep, $(per_step "$a_1300" "$a_300") allocations/doStep"

# FMI 3.0: the same binary through fmi3InstantiateCoSimulation and fmi3DoStep.
rm -rf "$out/fmi3" && mkdir -p "$out/fmi3"
(cd "$out/fmi3" && unzip -q ../../fmu/fmi3/FlappingWing.fmu)
md3="$out/fmi3/modelDescription.xml"
so3="$out/fmi3/binaries/x86_64-linux/FlappingWing.so"
token=$(sed -n 's/.*instantiationToken="\([^"]*\)".*/\1/p' "$md3" | head -1)
ir3() { # total Ir of one FMI 3.0 run: ir3 <steps> <prescribed> [strips] [read_lift]
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$host" 3 "$so3" "$token" "$1" 1e-3 "$2" "${3:-0}" "${4:-0}" 2>&1 \
        | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
allocs3() {
    valgrind --tool=memcheck "$host" 3 "$so3" "$token" "$1" 1e-3 "$2" "${3:-0}" "${4:-0}" 2>&1 \
        | sed -n 's/.*total heap usage: \([0-9,]*\) allocs.*/\1/p' | tr -d ,
}
for p in 0 1; do
    mode=$([ "$p" = 1 ] && echo "prescribed speed" || echo "torque-driven")
    i_hi=$(ir3 1200 "$p"); i_lo=$(ir3 200 "$p")
    a_hi=$(allocs3 1200 "$p"); a_lo=$(allocs3 200 "$p")
    end2=$("$host" 2 "$so" "$guid" 2000 1e-3 "$p" | sed 's/.*\(crankAngle.*\)/\1/')
    end3=$("$host" 3 "$so3" "$token" 2000 1e-3 "$p" | sed 's/.*\(crankAngle.*\)/\1/')
    same=$([ "$end2" = "$end3" ] && echo "the same $end2 as FMI 2.0 after 2 s" || echo "DIFFERENT from FMI 2.0: $end3 vs $end2")
    echo "FMI 3.0 $mode: $(per_step "$i_hi" "$i_lo") Ir/doStep, $(per_step "$a_hi" "$a_lo") allocations/doStep; $same"
done

for n in ${STRIPS:-}; do
    i_hi=$(ir 1200 0 "$n"); i_lo=$(ir 200 0 "$n")
    wall=$("$host" 2 "$so" "$guid" 5000 1e-3 0 "$n")
    us=$(echo "$wall" | sed -n 's/.*us_per_step \([0-9.]*\).*/\1/p')
    echo "strips $n (torque-driven): $(per_step "$i_hi" "$i_lo") Ir/doStep, $us us/doStep"
done

# No SIMD operation as an out-of-line call in a doStep: the strip lanes must inline whole into
# their feature-enabled closure (V3::vectorize), or a doStep gets several times slower. Lists
# every function callgrind saw that is a lane operation (wide's or pulp's f64x4, core::arch),
# but the CPU feature detection that runs once per process.
valgrind --tool=callgrind --callgrind-out-file="$out/callgrind.out" "$host" 2 "$so" "$guid" 300 1e-3 0 >/dev/null 2>&1
simd=$(callgrind_annotate --threshold=100 "$out/callgrind.out" 2>/dev/null \
    | grep -E 'core_arch|core::arch|wide::|f64x4|pulp::' | grep -vE 'V3::vectorize::imp_fastcall|__detect_is_available|_xgetbv' || true)
if [ -n "$simd" ]; then
    echo "out-of-line SIMD calls in a doStep:"; echo "$simd"; exit 1
fi
echo "no out-of-line SIMD call in a doStep (callgrind's function list, torque-driven)"
