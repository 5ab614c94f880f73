#!/usr/bin/env bash
# lnt's SAC and TD3 updates against RLtools' (rl-tools/rl-tools) at the same shapes, one
# thread each: observations 17, actions 6, 256-256 networks, two critics, batches 64 and
# 256, replay buffers of 10,000 random transitions. RLtools' side is bench/rltools_updates.cpp,
# built here with OpenBLAS from a source tree you point to (RLtools is not a dependency of
# lnt and nothing is fetched); lnt's side is `lnt bench --json -`. Interleaved round by round.
#
#   bench/rltools_updates.sh RLTOOLS_SOURCE_DIR [LNT_BINARY] [ROUNDS] [SECONDS]
#
# LNT_BINARY defaults to build/bin/lnt, ROUNDS to 5, SECONDS (per figure) to 3. Prints one
# line per round and the medians, and writes them to rltools_updates.csv in the current folder.
set -euo pipefail
rltools=${1:?usage: bench/rltools_updates.sh RLTOOLS_SOURCE_DIR [LNT_BINARY] [ROUNDS] [SECONDS]}
here=$(cd "$(dirname "$0")/.." && pwd)
lnt=${2:-$here/build/bin/lnt}
rounds=${3:-5}
seconds=${4:-3}
[ -f "$rltools/include/rl_tools/operations/cpu_mux.h" ] || { echo "error: $rltools is not an RLtools source tree"; exit 2; }
[ -x "$lnt" ] || { echo "error: $lnt is not an lnt binary (build it first)"; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
flags=(-std=c++17 -Ofast -march=native -DRL_TOOLS_BACKEND_ENABLE_OPENBLAS -DRL_TOOLS_BACKEND_ENABLE_BLAS
       -DRL_TOOLS_DISABLE_HDF5 -DRL_TOOLS_DISABLE_TENSORBOARD -DLNT_BENCH_HIDDEN=256
       -I "$rltools/include" -I /usr/include/x86_64-linux-gnu)
echo "building RLtools' SAC and TD3 updates at batches 64 and 256 with OpenBLAS..."
for algo in sac td3; do
  for batch in 64 256; do
    define=(); [ "$algo" = td3 ] && define=(-DLNT_BENCH_TD3)
    g++ "${flags[@]}" "${define[@]}" -DLNT_BENCH_BATCH="$batch" "$here/bench/rltools_updates.cpp" \
      -o "$work/rltools_${algo}_$batch" -lopenblas -lpthread &
  done
done
wait

csv=rltools_updates.csv
echo "algo,batch,round,rltools_updates_per_second,lnt_updates_per_second" > "$csv"
for r in $(seq 1 "$rounds"); do
  declare -A theirs=()
  for algo in sac td3; do
    for batch in 64 256; do
      theirs[$algo$batch]=$("$work/rltools_${algo}_$batch" "$seconds" |
        python3 -c 'import json, sys; print(json.load(sys.stdin)["updates_per_second"])')
    done
  done
  "$lnt" bench --seconds "$seconds" --json - 2> /dev/null > "$work/lnt.json"
  for algo in sac td3; do
    for batch in 64 256; do
      mine=$(python3 - "$work/lnt.json" "$algo" "$batch" <<'EOF'
import json, sys
report = json.load(open(sys.argv[1]))
row = next(b for b in report["batches"] if b["batch"] == int(sys.argv[3]))
print(row[sys.argv[2] + "_updates_per_second"])
EOF
)
      echo "round $r: $algo batch $batch: RLtools ${theirs[$algo$batch]} /s, lnt $mine /s"
      echo "$algo,$batch,$r,${theirs[$algo$batch]},$mine" >> "$csv"
    done
  done
done
python3 - "$csv" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for algo in ("sac", "td3"):
    for batch in ("64", "256"):
        mine = [r for r in rows if r["algo"] == algo and r["batch"] == batch]
        a = statistics.median(float(r["rltools_updates_per_second"]) for r in mine)
        b = statistics.median(float(r["lnt_updates_per_second"]) for r in mine)
        ratios = sorted(float(r["lnt_updates_per_second"]) / float(r["rltools_updates_per_second"]) for r in mine)
        print(f"{algo} batch {batch}: medians RLtools {a:.1f} /s, lnt {b:.1f} /s; lnt / RLtools {b / a:.2f} "
              f"(rounds {ratios[0]:.2f}-{ratios[-1]:.2f})")
EOF
