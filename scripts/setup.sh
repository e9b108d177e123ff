#!/usr/bin/env bash
# Installs what the FMU's build and tests need: libclang (bindgen of the FMI headers in the
# dev-dependencies), nm (binutils), gcc and valgrind (scripts/memcheck.sh) and the Python
# virtual environment .venv from requirements.txt. Idempotent; sourced by scripts/test.sh and
# scripts/run.sh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

need_apt=()
# bindgen loads libclang.so or libclang-N.so; libclang-cpp.so (often installed alone) is not it.
if ! ldconfig -p 2>/dev/null | grep -qE 'libclang(-[0-9.]+)?\.so' && ! ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1; then
    need_apt+=(libclang-dev)
fi
command -v nm >/dev/null 2>&1 || need_apt+=(binutils)
# ecospy's native library (the SSP host ecos) links libtbb.so.12.
ldconfig -p 2>/dev/null | grep -q 'libtbb\.so\.12' || need_apt+=(libtbb12)
# The memcheck session of scripts/memcheck.sh: a C compiler and valgrind.
command -v gcc >/dev/null 2>&1 || need_apt+=(gcc)
command -v valgrind >/dev/null 2>&1 || need_apt+=(valgrind)
if [ ${#need_apt[@]} -gt 0 ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need_apt[@]}"
fi

PY="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ] || ! cmp -s requirements.txt .venv/requirements.installed; then
    "$PY" -m venv .venv
    .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt
    cp requirements.txt .venv/requirements.installed
fi
# The co-simulation package cosim/ (masters, SSP reader, the `flapping-campaign` command),
# editable so that the Dask workers import the working tree.
if [ ! -x .venv/bin/flapping-campaign ] || ! cmp -s cosim/pyproject.toml .venv/cosim-pyproject.installed; then
    .venv/bin/python -m pip install -q --disable-pip-version-check --no-deps -e cosim
    cp cosim/pyproject.toml .venv/cosim-pyproject.installed
fi
