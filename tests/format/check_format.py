#!/usr/bin/env python3
"""Every C++ source of lnt follows the root .clang-format: names each file that
does not, with the command that formats it, and exits 1. clang-format 14 is
Debian 12's, installed by scripts/setup.sh; another version may format
differently, so the check asks for that one."""
import pathlib
import shutil
import subprocess
import sys

FOLDERS = ["apps", "bench", "examples", "include", "python/src", "src", "tests"]
SUFFIXES = {".cpp", ".hpp", ".h", ".cc"}


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    tool = shutil.which("clang-format-14")
    if tool is None:
        print("clang-format-14 is missing: scripts/setup.sh installs it (Debian's clang-format)")
        return 1
    files = sorted(p for folder in FOLDERS for p in (root / folder).rglob("*") if p.suffix in SUFFIXES)
    if not files:
        print(f"no C++ sources under {root}")
        return 1
    # one call for every file; each place that differs is a line "FILE:LINE:COL: error: ..."
    run = subprocess.run([tool, "--style=file", "--dry-run", "--Werror", *map(str, files)], capture_output=True,
                         text=True)
    named = {line.split(":", 1)[0] for line in run.stderr.splitlines() if ": error: " in line}
    wrong = [p.relative_to(root) for p in files if str(p) in named]
    if run.returncode != 0 and not wrong:
        print("clang-format-14 failed:\n" + run.stderr)
        return 1
    if wrong:
        print(f"{len(wrong)} of {len(files)} sources do not follow .clang-format:")
        for path in wrong:
            print(f"  {path}")
        print("format them with: clang-format-14 -i " + " ".join(str(p) for p in wrong))
        return 1
    print(f"{len(files)} sources follow .clang-format")
    return 0


if __name__ == "__main__":
    sys.exit(main())
