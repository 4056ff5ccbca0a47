#!/usr/bin/env bash
# Type-checks footlight's library and binary for the desktops CI cannot run on: Windows
# (x86_64-pc-windows-gnu) and macOS (aarch64-apple-darwin), with the graphics APIs
# Cargo.toml gives each (DX12, Vulkan, GL; Metal). `cargo check` compiles every Rust line
# for the target, wgpu's DX12 and Metal back ends included; nothing is linked or run, and
# the tests and benchmarks are not built (they use Linux's wait4, inodes and shell scripts).
#
# nv-flip (the FLIP metric of `footlight compare`) builds C++: MinGW's g++ compiles it for
# Windows; for macOS, whose SDK is not in Debian, an empty object stands in, so only its
# Rust side is checked there. docs/architecture.md ("Backends") says what this proves.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=(x86_64-pc-windows-gnu aarch64-apple-darwin)
rustup target add "${targets[@]}"
command -v x86_64-w64-mingw32-g++ >/dev/null || {
    echo "tools/cross_check.sh: MinGW's C++ compiler is missing (apt-get install g++-mingw-w64-x86-64-posix)" >&2
    exit 1
}

stub=$(mktemp -d)
trap 'rm -rf "$stub"' EXIT
cat >"$stub/c++" <<'STUB'
#!/bin/sh
# An empty object file wherever one is asked for (-o FILE or -FoFILE).
prev=""
for a in "$@"; do
    [ "$prev" = "-o" ] && : >"$a"
    case "$a" in -Fo*) : >"${a#-Fo}" ;; esac
    prev="$a"
done
STUB
chmod +x "$stub/c++"

# nv-flip's C++ warns a great deal; its lines are left out of the log (errors stay).
quiet() { "$@" 2>&1 | { grep -v '^warning: nv-flip-sys@' || true; }; }
for target in "${targets[@]}"; do
    echo "== cargo check --target $target"
    case "$target" in
    *apple*) CXX_aarch64_apple_darwin="$stub/c++" AR_aarch64_apple_darwin=ar \
        quiet cargo check --quiet --target "$target" ;;
    *) quiet cargo check --quiet --target "$target" ;;
    esac
done
echo "footlight's library and binary type-check for ${targets[*]}"
