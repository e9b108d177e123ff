#!/usr/bin/env bash
# valgrind memcheck of a small C host (tests/c_host/session_host.c) driving each packaged
# FMU's shared library: a co-simulation session with FMU states and the error state, a
# model-exchange session and instantiate/free churn. Fails on any memcheck error or any
# definitely/indirectly lost block. Needs target/fmu/*.fmu (cargo run --release -p packaging).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
gcc -O1 -g -Wall -Wextra -Werror -o "$work/session_host" tests/c_host/session_host.c -ldl
for fmu in target/fmu/FlappingWing.fmu target/fmu/DcMotorDrive.fmu; do
    # The library, the GUID, the first input with its start value and every output's vr.
    args=$(python3 - "$fmu" "$work" <<'PY'
import sys, zipfile, xml.etree.ElementTree as ET
fmu, work = sys.argv[1], sys.argv[2]
z = zipfile.ZipFile(fmu)
md = ET.fromstring(z.read("modelDescription.xml"))
ident = md.find("CoSimulation").get("modelIdentifier")
lib = z.extract(f"binaries/linux64/{ident}.so", work)
svs = md.find("ModelVariables")
inp = next(v for v in svs if v.get("causality") == "input")
outs = [v.get("valueReference") for v in svs if v.get("causality") == "output"]
print(lib, md.get("guid"), inp.get("valueReference"), inp.find("Real").get("start"), *outs)
PY
)
    echo "== memcheck $(basename "$fmu")"
    # shellcheck disable=SC2086
    valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
        --errors-for-leak-kinds=definite,indirect --quiet "$work/session_host" $args
done
