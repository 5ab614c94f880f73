#!/usr/bin/env bash
# Installs lnt from a build tree into a temporary prefix, builds this example
# against the installed package (moved after the install), trains it briefly
# with the library, plotting without being told where the plot script is, then
# uses the whole command line on it (corridor-lnt: check-env, a sweep whose
# runs start corridor-lnt again, eval, export), and acts with the export
# (corridor-deploy). Used by the test suite.
# Usage: check.sh LNT_BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
# installed into one prefix, then moved: nothing may depend on where it was installed
cmake --install "$build" --prefix "$work/installed" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
mv "$work/installed" "$work/prefix"
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work.configure.log" 2>&1 \
  || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/build" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
cd "$work"
env -u LNT_PLOT_SCRIPT \
  "$work/build/corridor" "$here/corridor.toml" run.output_dir="$work/runs" run.progress_every_seconds=100
test -f "$work/runs/corridor-lnt-seed0/summary.json"
test -f "$work/runs/corridor-lnt-seed0/plots/training.png"
# the whole command line, with the corridor registered
cli="$work/build/corridor-lnt"
"$cli" --version
"$cli" check-env corridor --steps 500
env -u LNT_PLOT_SCRIPT \
  "$cli" sweep "$here/corridor.toml" --seeds 2 --jobs 2 --set run.total_steps=600 --out "$work/sweep" > "$work/sweep.log" 2>&1 \
  || { cat "$work/sweep.log"; exit 1; }
grep -q "^corridor  *2 " "$work/sweep/table.txt" || { cat "$work/sweep/table.txt"; exit 1; }
"$cli" eval "$work/sweep/corridor-seed1" --episodes 2
"$cli" sweep --status "$work/sweep" | grep -q "2 runs: 2 finished"
# the trained policy and its abort test, exported and used outside training
"$cli" export "$work/runs/corridor-lnt-seed0" --out "$work/export"
"$work/build/corridor-deploy" "$work/export" | tee "$work/deploy.log"
grep -q "^deployed corridor episode: " "$work/deploy.log"
test -f "$work/sweep/plots/compare_training.png"
# the moved install's own binary finds its plot script too
env -u LNT_PLOT_SCRIPT "$work/prefix/bin/lnt" plot "$work/runs/corridor-lnt-seed0" --out "$work/replot"
test -f "$work/replot/training.png"
