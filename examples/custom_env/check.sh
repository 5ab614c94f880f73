#!/usr/bin/env bash
# Installs lnt from a build tree into a temporary prefix, builds this example
# against the installed package and trains it briefly. Used by the test suite.
# Usage: check.sh LNT_BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work.configure.log" 2>&1 \
  || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/build" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
cd "$work"
LNT_PLOT_SCRIPT="$work/prefix/share/lnt/lnt_plot.py" \
  "$work/build/corridor" "$here/corridor.toml" run.output_dir="$work/runs" run.progress_every_seconds=100
test -f "$work/runs/corridor-lnt-seed0/summary.json"
test -f "$work/runs/corridor-lnt-seed0/plots/training.png"
