#!/usr/bin/env bash
# The checks that keep docs/architecture.md true, as .ci/run runs them. Each prints what
# breaks its rule; the script exits 1 when any does.
set -uo pipefail
cd "$(dirname "$0")/.."
failed=0
fail() { echo "architecture: $*"; failed=1; }

# Short functions: none in src over 80 lines.
python3 tools/fn_lengths.py --limit 80 src || fail "functions over 80 lines (above)"

# No import cycle between files, and each type implemented in its own file; the checker
# first shows it finds the cycles it must.
python3 tools/import_cycles.py --self-test || fail "the import checker misses known cycles"
python3 tools/import_cycles.py src || fail "import cycles or split impls (above)"

# The command line is the binary's side: only src/commands/ imports it and the commands.
found=$(grep -rln "crate::commands\|crate::cli" src --include=*.rs | grep -v "^src/commands/")
[ -z "$found" ] || fail "outside src/commands/, these import the command line: $found"

# The scene, the script, frame selection, images and files know no GPU.
found=$(grep -rln "wgpu" src/scene src/script src/frames.rs src/image.rs src/output)
[ -z "$found" ] || fail "these name wgpu, which only src/render/ may: $found"

# Output is sinks only: it is given frames and drives no renderer, so it names neither the
# renderer nor the job that drives it; and the layers a frame passes before it do not
# reach into it for a helper (hashes and atomic writes are foundations).
found=$(grep -rlnE "crate::(render|job)\b" src/output)
[ -z "$found" ] || fail "output names render or job, which drive it: $found"
found=$(grep -rln "crate::output" src/scene src/script src/render src/frames.rs src/image.rs)
[ -z "$found" ] || fail "these name output, which comes after them: $found"

# The GPU's structs (the only Pod types) are in one file, checked against the shader.
found=$(grep -rlnE "derive\(.*Pod|impl.*Pod for" src --include=*.rs | grep -v "^src/render/gpu/gpu_types.rs$")
[ -z "$found" ] || fail "Pod types outside render/gpu/gpu_types.rs: $found"

# The performance page stays a page a user reads, not a notebook: its history goes to commit
# messages (it grew from 292 to 464 lines once nothing checked it).
lines=$(wc -l < docs/performance.md)
[ "$lines" -le 300 ] || fail "docs/performance.md is $lines lines, more than 300: move history to commit messages"

[ "$failed" = 0 ] && echo "architecture: every check holds"
exit "$failed"
