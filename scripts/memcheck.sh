#!/usr/bin/env bash
# valgrind memcheck of small C hosts (tests/c_host/session_host.c; session_host3.c for the
# FMI 3.0 FMUs) driving each packaged FMU's shared library: a co-simulation session with
# FMU states and the error state, a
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

# The FMI 3.0 FMUs: the same binary through the FMI 3.0 functions (tests/c_host/session_host3.c),
# with Configuration Mode, the arrays and an error ending in Terminated.
gcc -O1 -g -Wall -Wextra -Werror -o "$work/session_host3" tests/c_host/session_host3.c -ldl
for fmu in target/fmu/fmi3/FlappingWing.fmu target/fmu/fmi3/DcMotorDrive.fmu; do
    args=$(python3 - "$fmu" "$work" <<'PY'
import sys, zipfile, xml.etree.ElementTree as ET
fmu, work = sys.argv[1], sys.argv[2]
z = zipfile.ZipFile(fmu)
md = ET.fromstring(z.read("modelDescription.xml"))
ident = md.find("CoSimulation").get("modelIdentifier")
lib = z.extract(f"binaries/x86_64-linux/{ident}.so", work + "/fmi3")
mv = list(md.find("ModelVariables"))
inp = next(v for v in mv if v.get("causality") == "input")
structural = next((v.get("valueReference") for v in mv if v.get("causality") == "structuralParameter"), "-1")
arrays = [v.get("valueReference") for v in mv if v.find("Dimension") is not None]
outs = [v.get("valueReference") for v in mv if v.get("causality") == "output" and v.find("Dimension") is None]
print(lib, md.get("instantiationToken"), inp.get("valueReference"), inp.get("start"), structural, len(arrays), *arrays, *outs)
PY
)
    echo "== memcheck FMI 3.0 $(basename "$fmu")"
    # shellcheck disable=SC2086
    valgrind --tool=memcheck --error-exitcode=99 --leak-check=full \
        --errors-for-leak-kinds=definite,indirect --quiet "$work/session_host3" $args
done
