#!/usr/bin/env bash
# Installs lnt from a build tree into a temporary prefix, builds this example
# against the installed package (moved after the install), trains it briefly
# with the library, plotting without being told where the plot script is, then
# uses the whole command line on it (corridor-lnt: check-env, train, train
# --resume with rows equal to an unbroken run's, a sweep whose runs start
# corridor-lnt again, eval, export), and acts with the export
# (corridor-deploy); then the installed lnt with the corridor as a plugin:
# check-env, train, train --resume (rows equal to an unbroken run's), eval,
# export and a 2-seed sweep, the last ones loading the plugin the run folder
# records once trusted (--trust-plugins), or in LNT_PLUGINS; untrusted, the
# folder's plugin is named and not loaded (exit 2), and --status and --collect
# load none. Used by the test suite.
# Usage: check.sh LNT_BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"

# Train the corridor to 1500 steps, and to 700 then resumed to 1500 (the resume without the
# arguments after the program: a plugin the run folder records is trusted): the same progress.csv
# rows but for the last column (wall_seconds). Usage: expect_resume_equals_unbroken DIR PROGRAM [ARGS]
expect_resume_equals_unbroken() {
  local dir=$1
  shift
  "$@" train "$here/corridor-lnt.toml" run.total_steps=1500 run.output_dir="$dir" run.name=whole --no-plots --no-progress
  "$@" train "$here/corridor-lnt.toml" run.total_steps=700 run.output_dir="$dir" run.name=resumed --no-plots --no-progress
  "$1" --trust-plugins train --resume "$dir/resumed" run.total_steps=1500 --no-plots --no-progress
  cmp <(cut -d, -f1-21 "$dir/whole/progress.csv") <(cut -d, -f1-21 "$dir/resumed/progress.csv")
  echo "resumed run: $(wc -l < "$dir/resumed/progress.csv") lines of progress.csv equal to the unbroken run's"
}
# installed into one prefix, then moved: nothing may depend on where it was installed
cmake --install "$build" --prefix "$work/installed" > "$work.install.log" 2>&1 || { cat "$work.install.log"; exit 1; }
mv "$work/installed" "$work/prefix"
cmake -S "$here" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work.configure.log" 2>&1 \
  || { cat "$work.configure.log"; exit 1; }
cmake --build "$work/build" > "$work.build.log" 2>&1 || { cat "$work.build.log"; exit 1; }
cd "$work"
env -u LNT_PLOT_SCRIPT \
  "$work/build/corridor" "$here/corridor-lnt.toml" run.output_dir="$work/runs" run.progress_every_seconds=100
test -f "$work/runs/corridor-lnt-seed0/summary.json"
test -f "$work/runs/corridor-lnt-seed0/plots/training.png"
# the whole command line, with the corridor registered
cli="$work/build/corridor-lnt"
"$cli" --version
"$cli" check-env corridor --steps 500
expect_resume_equals_unbroken "$work/cli" "$cli"
env -u LNT_PLOT_SCRIPT \
  "$cli" sweep "$here/corridor-lnt.toml" --seeds 2 --jobs 2 --set run.total_steps=600 --out "$work/sweep" > "$work/sweep.log" 2>&1 \
  || { cat "$work/sweep.log"; exit 1; }
grep -q "^corridor-lnt  *2 " "$work/sweep/table.txt" || { cat "$work/sweep/table.txt"; exit 1; }
"$cli" eval "$work/sweep/corridor-lnt-seed1" --episodes 2
# the corridor's own parameter, swept: two lengths, each run's resolved config holding its own
"$cli" sweep "$here/corridor-lnt.toml" --seeds 1 --jobs 2 --set run.total_steps=400 --grid env.length=6,12 \
  --out "$work/lengths" > "$work/lengths.log" 2>&1 || { cat "$work/lengths.log"; exit 1; }
grep -qx "length = 6" "$work/lengths/corridor-lnt-length=6-seed0/config.toml"
grep -qx "length = 12" "$work/lengths/corridor-lnt-length=12-seed0/config.toml"
grep -q "^corridor-lnt length=12  *1 " "$work/lengths/table.txt" || { cat "$work/lengths/table.txt"; exit 1; }
set +e
"$cli" train "$here/corridor-lnt.toml" env.length=2 > "$work/short.txt" 2>&1
short=$?
set -e
cat "$work/short.txt"
[ "$short" -eq 2 ] && grep -q "env.length" "$work/short.txt"
"$cli" sweep --status "$work/sweep" | grep -q "2 runs: 2 finished"
# the trained policy and its abort test, exported and used outside training
"$cli" export "$work/runs/corridor-lnt-seed0" --out "$work/export"
"$work/build/corridor-deploy" "$work/export" | tee "$work/deploy.log"
grep -q "^deployed corridor episode: " "$work/deploy.log"
# the run folder itself gives the same episode
"$work/build/corridor-deploy" "$work/runs/corridor-lnt-seed0" | cmp - "$work/deploy.log"
test -f "$work/sweep/plots/curves.png"
# the moved install's own binary finds its plot script too
env -u LNT_PLOT_SCRIPT "$work/prefix/bin/lnt" plot "$work/runs/corridor-lnt-seed0" --out "$work/replot"
test -f "$work/replot/training.png"

# the installed lnt itself, with the corridor as a plugin
lnt_bin="$work/prefix/bin/lnt"
plugin="$work/build/libcorridor_plugin.so"
"$lnt_bin" --plugin "$plugin" check-env corridor --steps 500
expect_resume_equals_unbroken "$work/plugin" "$lnt_bin" --plugin "$plugin"
grep -qx "$plugin" "$work/plugin/resumed/plugins.txt"
# a run folder is data: its plugin loads only when named or trusted
set +e
"$lnt_bin" eval "$work/plugin/whole" --episodes 2 > "$work/untrusted.txt" 2>&1
untrusted=$?
set -e
cat "$work/untrusted.txt"
[ "$untrusted" -eq 2 ] && grep -q "records the plugin '$plugin'" "$work/untrusted.txt" &&
  grep -q -- "--trust-plugins" "$work/untrusted.txt"
"$lnt_bin" --trust-plugins eval "$work/plugin/whole" --episodes 2
"$lnt_bin" --plugin "$plugin" export "$work/plugin/whole" --out "$work/plugin-export"
"$work/build/corridor-deploy" "$work/plugin-export"
LNT_PLUGINS="$plugin" "$lnt_bin" sweep "$here/corridor-lnt.toml" --seeds 2 --jobs 2 --set run.total_steps=600 \
  --out "$work/plugin-sweep" > "$work/plugin-sweep.log" 2>&1 || { cat "$work/plugin-sweep.log"; exit 1; }
grep -q "^corridor-lnt  *2 " "$work/plugin-sweep/table.txt" || { cat "$work/plugin-sweep/table.txt"; exit 1; }
# the sweep's folder names the plugin too
"$lnt_bin" sweep --status "$work/plugin-sweep" | grep -q "2 runs: 2 finished"
"$lnt_bin" sweep --collect "$work/plugin-sweep" > /dev/null
# without it the corridor is unknown, and a plugin that is no plugin is named
set +e
"$lnt_bin" check-env corridor > "$work/unknown.txt" 2>&1
unknown=$?
"$lnt_bin" --plugin "$work/build/corridor" envs > "$work/notaplugin.txt" 2>&1
notaplugin=$?
set -e
cat "$work/unknown.txt" "$work/notaplugin.txt"
[ "$unknown" -eq 2 ] && grep -q "unknown environment 'corridor'" "$work/unknown.txt"
[ "$notaplugin" -eq 2 ] && grep -q "cannot be loaded" "$work/notaplugin.txt"
echo "custom environment: checked"
