"""lnt.evaluate (a run folder, a policy: the mean, its interval and the idle policy beside it), lnt.export
(its models run in ONNX Runtime on their check rows) and lnt.sweep (two seeds in this process, its table)."""
import json
import os
import subprocess

import numpy as np
import pytest

import lnt
from conftest import SOURCE_DIR

GRID = SOURCE_DIR / "configs" / "gridworld4x4-lnt.toml"
DEPLOY = SOURCE_DIR / "tests" / "deploy"


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory):
    folder = tmp_path_factory.mktemp("tools") / "grid"
    lnt.train(GRID, ["run.total_steps=3000", "lnt.q_min=-9", "run.eval_episodes=4"], run_dir=folder,
              progress=False, plots=False)
    return folder


def test_evaluate_gives_a_run_folders_own_evaluation_with_the_idle_policy(grid_run):
    summary = json.loads((grid_run / "summary.json").read_text())
    e = lnt.evaluate(grid_run, episodes=4)  # the episodes of the run's own final evaluation
    assert e.episodes == 4 and e.mean_return == summary["final_eval"]["mean_return"]
    assert e.success_rate == summary["final_eval"]["success_rate"]
    assert e.idle_return == summary["idle_eval"]["mean_return"] == -30.0
    assert e.interval[0] <= e.mean_return <= e.interval[1] and len(e.returns) == 4
    assert np.isclose(np.mean(e.returns), e.mean_return)


def test_evaluate_takes_a_policy_and_names_a_missing_environment():
    e = lnt.evaluate(lambda obs: 0, episodes=5, env="gridworld-4x4")  # the idle policy itself
    assert e.mean_return == e.idle_return == -30.0 and e.interval == (-30.0, -30.0) and e.success_rate == 0.0
    with pytest.raises(lnt.UserError, match="name the environment"):
        lnt.evaluate(lambda obs: 0)


def test_export_writes_models_that_onnx_runtime_runs_as_lnt_answers(grid_run, tmp_path):
    if not (DEPLOY / "node_modules" / "onnxruntime-node" / "package.json").exists():
        pytest.skip("onnxruntime-node is not installed in tests/deploy: run scripts/setup.sh")
    files = lnt.export(grid_run, tmp_path / "export")
    assert {f.name for f in files} >= {"forward_policy.onnx", "reset_policy.onnx", "abort_test.onnx", "check.json"}
    out = subprocess.run(["node", str(DEPLOY / "run_onnx.js"), str(tmp_path / "export"), "--both-verdicts"],
                         env={**os.environ, "NODE_PATH": str(DEPLOY / "node_modules")}, capture_output=True,
                         text=True)
    assert out.returncode == 0, out.stdout + out.stderr


def test_sweep_runs_two_seeds_in_this_process_and_gives_its_table(tmp_path):
    result = lnt.sweep(GRID, ["run.total_steps=600", "run.eval_every_steps=0"], seeds=2, out=tmp_path / "sweep")
    assert result.folder == tmp_path / "sweep"
    runs = sorted(p.parent.name for p in result.folder.glob("*/summary.json"))
    assert runs == ["gridworld4x4-lnt-seed0", "gridworld4x4-lnt-seed1"]
    assert result.table == (result.folder / "table.txt").read_text() and "gridworld4x4-lnt" in result.table
    written = {p: p.stat().st_mtime_ns for p in result.folder.glob("*/summary.json")}
    again = lnt.sweep(GRID, ["run.total_steps=600", "run.eval_every_steps=0"], seeds=2, out=tmp_path / "sweep")
    assert again.table == result.table
    assert {p: p.stat().st_mtime_ns for p in written} == written  # both runs finished before: kept, not run again
