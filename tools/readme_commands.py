#!/usr/bin/env python3
"""The README's own commands, read from it, for .ci/run to run as they are written.

    python3 tools/readme_commands.py render     the command that renders the demo
    python3 tools/readme_commands.py test       the command that runs the tests
    python3 tools/readme_commands.py --check-demo DIR
                                                exit 1 unless DIR holds the demo's 48
                                                frames (frame_0000.png ... frame_0047.png)
                                                and its manifest.json

The commands are the non-comment lines of the ```sh blocks of the section "Set up on a
fresh machine": exactly one of them runs `cargo test`, and exactly one other renders. So
changing the README changes what CI runs, and a README that drifts from one command each
fails here, loudly.
"""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEADING = "## Set up on a fresh machine"
DEMO_FRAMES = 48


def section_commands(readme):
    """The shell commands of the setup section, in order."""
    start = readme.find(HEADING)
    if start < 0:
        sys.exit(f"README.md has no '{HEADING}' section")
    section = readme[start + len(HEADING):]
    end = section.find("\n## ")
    section = section if end < 0 else section[:end]
    commands, in_block = [], False
    for line in section.splitlines():
        trimmed = line.strip()
        if trimmed.startswith("```"):
            in_block = not in_block and trimmed == "```sh"
            continue
        if in_block and trimmed and not trimmed.startswith("#"):
            commands.append(trimmed)
    return commands


def command(kind):
    readme = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    commands = section_commands(readme)
    tests = [c for c in commands if "cargo test" in c]
    renders = [c for c in commands if "cargo test" not in c]
    if len(tests) != 1 or len(renders) != 1:
        sys.exit(f"'{HEADING}' must give one command that renders the demo and one that "
                 f"runs the tests; it gives {commands}")
    return tests[0] if kind == "test" else renders[0]


def check_demo(folder):
    missing = [f"frame_{i:04}.png" for i in range(DEMO_FRAMES)
               if not os.path.isfile(os.path.join(folder, f"frame_{i:04}.png"))]
    if not os.path.isfile(os.path.join(folder, "manifest.json")):
        missing.append("manifest.json")
    if missing:
        print(f"{folder} lacks {', '.join(missing[:5])}{' ...' if len(missing) > 5 else ''}")
        return 1
    print(f"{folder}: the demo's {DEMO_FRAMES} frames and its manifest")
    return 0


def main():
    args = sys.argv[1:]
    if args[:1] == ["--check-demo"] and len(args) == 2:
        return check_demo(args[1])
    if args in (["render"], ["test"]):
        print(command(args[0]))
        return 0
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main())
