#!/bin/sh
# cargo's target runner for x86_64-pc-windows-gnu test binaries (scripts/test-cross-rust.sh):
# runs one under wine, with the test-only bcryptprimitives.dll stand-in beside it.
exe="$1"; shift
dir=$(dirname "$exe")
here=$(cd "$(dirname "$0")" && pwd)
[ -f "$dir/bcryptprimitives.dll" ] || x86_64-w64-mingw32-gcc -O1 -shared \
    -o "$dir/bcryptprimitives.dll" "$here/bcryptprimitives.c" -ladvapi32
WINEPREFIX="${WINEPREFIX:-$here/../../../target/wine}" WINEDEBUG=-all exec wine "$exe" "$@"
