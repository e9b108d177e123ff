#!/usr/bin/env bash
# Installs what `cargo run --release -p packaging -- --platforms all` and tests/test_platforms.py
# need on Debian 12, from Debian's packages alone (docs/platforms.md):
# - rustc-web, cargo-web, rust-web-src: a Rust toolchain with the standard library's source,
#   which builds std for x86_64-pc-windows-gnu and aarch64-unknown-linux-gnu (-Zbuild-std);
#   bookworm-security carries a current one (1.96 when written), bookworm main's 1.85 is too
#   old for Cargo.lock;
# - gcc-mingw-w64-x86-64 and gcc-aarch64-linux-gnu with libc6-dev-arm64-cross: the linkers and
#   the C compilers of the test hosts;
# - wine (wine64) and qemu-user: the Windows and aarch64 test hosts run under them.
# Idempotent; scripts/test.sh runs it. Without these packages the host build still works.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

need=()
[ -x /usr/bin/cargo ] && [ -x /usr/bin/rustc ] || need+=(rustc-web cargo-web)
[ -d /usr/lib/rustlib/src/rust/library/std ] || need+=(rust-web-src)
command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || need+=(gcc-mingw-w64-x86-64)
command -v aarch64-linux-gnu-gcc >/dev/null 2>&1 || need+=(gcc-aarch64-linux-gnu)
[ -d /usr/aarch64-linux-gnu/lib ] || need+=(libc6-dev-arm64-cross)
command -v wine >/dev/null 2>&1 || need+=(wine wine64)
command -v qemu-aarch64 >/dev/null 2>&1 || need+=(qemu-user)
if [ ${#need[@]} -gt 0 ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}"
fi
# Debian's rustc builds the cross targets: older than rustup's, it may be too old for a
# dependency in Cargo.lock (bookworm main's 1.85 is); say so before the build does.
have=$(/usr/bin/rustc -V | awk '{print $2}')
want=$(rustc -V | awk '{print $2}')
if [ "$(printf '%s\n%s\n' "$want" "$have" | sort -V | head -1)" != "$want" ]; then
    echo "setup-cross: warning: Debian's rustc $have is older than rustup's $want; if the cross" \
        "build fails on a dependency's Rust version, enable bookworm-security" >&2
fi
