#!/usr/bin/env bash
# The SHA-256 of frames of every example script and conformance scene, on each backend, and
# of the bounds the CPU reference blesses with: what "pixels unchanged" is checked against
# across a refactor. Run it with the build before and after a change and diff the outputs.
#
#     tools/frame_digests.sh BINARY [BACKEND...]      (default backends: vulkan gl cpu)
#
# Each script renders frames 0 and 12, or 0 alone where it has fewer (conformance
# scenes: all their frames); the CPU
# reference renders frame 0 only (it is slow). The bounds are those `check --update`
# writes for the conformance scenes.
set -uo pipefail
cd "$(dirname "$0")/.."
bin=$(realpath "$1")
shift
backends=("$@")
[ $# -eq 0 ] && backends=(vulkan gl cpu)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
digest() { (cd "$1" && find . -name '*.png' -o -name '*.exr' | sort | xargs -r sha256sum); }
for backend in "${backends[@]}"; do
    for script in scripts/*.rhai tests/scenes/*.rhai; do
        name=$(basename "$(dirname "$script")")/$(basename "$script" .rhai)
        out="$work/$backend/$name"
        frames=(--frames 0..1)
        case "$script:$backend" in
            tests/scenes/*:cpu) ;;
            tests/scenes/*) frames=() ;;
            *:cpu) ;;
            *) frames=(--frames 0,12) ;;
        esac
        render() { "$bin" render "$script" --backend "$backend" "$@" --out "$out" -q >/dev/null 2>"$work/err"; }
        # A script of fewer than 13 frames: its first.
        if ! render "${frames[@]}" && ! render --frames 0..1; then
            echo "$backend $name: not rendered: $(tail -1 "$work/err")"
            continue
        fi
        digest "$out" | sed "s|^|$backend $name |"
    done
done
mkdir -p "$work/golden"
"$bin" check --update --backend cpu --golden "$work/golden" >/dev/null 2>&1 \
    || echo "check --update: failed"
digest "$work/golden" | sed "s|^|bless |"
