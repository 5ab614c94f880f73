#!/usr/bin/env bash
# The test of `lnt export`: trains a short gridworld (Double DQN) and a short
# cliff-cheetah (SAC) run of Leave No Trace, exports each, checks every model
# with onnx.checker, and runs them in ONNX Runtime (run_onnx.js) on the
# export's 200 check rows against lnt's own answers. Q_min is set so that the
# rows hold vetoes and allowed actions both. Also: a status-quo run exports its
# forward policy alone; a folder that is no run is refused with exit 2.
# Usage: check_export.sh BUILD_DIR WORK_DIR
set -euo pipefail
build=$1
work=$2
here="$(cd "$(dirname "$0")" && pwd)"
lnt="$build/bin/lnt"
configs="$here/../../configs"
if [ ! -f "$here/node_modules/onnxruntime-node/package.json" ]; then
  echo "onnxruntime-node is not installed in $here: run scripts/setup.sh" >&2
  exit 1
fi
rm -rf "$work" && mkdir -p "$work"
"$lnt" train "$configs/gridworld4x4-lnt.toml" run.total_steps=3000 lnt.q_min=-9 run.output_dir="$work" run.name=grid \
  --no-plots --no-progress >/dev/null
"$lnt" train "$configs/cliff-cheetah-lnt.toml" run.total_steps=1500 forward.learning_starts=500 \
  reset.learning_starts=500 lnt.q_min=-2 run.output_dir="$work" run.name=cheetah --no-plots --no-progress >/dev/null
"$lnt" train "$configs/gridworld4x4-status_quo.toml" run.total_steps=1000 run.output_dir="$work" run.name=status_quo \
  --no-plots --no-progress >/dev/null
for run in grid cheetah; do
  "$lnt" export "$work/$run" --out "$work/$run-export"
  /usr/bin/python3 - "$work/$run-export" <<'PY'
import sys, onnx
folder = sys.argv[1]
for name in ["forward_policy", "reset_policy", "abort_test"]:
    model = onnx.load(f"{folder}/{name}.onnx")
    onnx.checker.check_model(model, full_check=True)
    print(f"{name}.onnx: onnx.checker passes (opset {model.opset_import[0].version}, "
          f"inputs {[i.name for i in model.graph.input]}, outputs {[o.name for o in model.graph.output]})")
PY
  NODE_PATH="$here/node_modules" node "$here/run_onnx.js" "$work/$run-export" --both-verdicts
done
"$lnt" export "$work/status_quo"
test -f "$work/status_quo/export/forward_policy.onnx"
test ! -e "$work/status_quo/export/abort_test.onnx"
NODE_PATH="$here/node_modules" node "$here/run_onnx.js" "$work/status_quo/export"
set +e
"$lnt" export "$work/nowhere" 2>"$work/refused.txt"
rc=$?
set -e
cat "$work/refused.txt"
[ "$rc" -eq 2 ] && grep -q "is not a run folder" "$work/refused.txt"
echo "lnt export: checked"
