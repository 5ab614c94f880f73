"""A Python environment named in a config by import path (env.python = "ledge:Ledge", examples/python/ledge.py,
which imports no lnt): the lnt binary imports it in its own Python for train, a 2-seed sweep over one of its
keyword arguments (--grid env.length=6,10), eval, export (the models run in ONNX Runtime) and check-env; a run
folder's config imports it only when named or trusted; and the Python module imports it for lnt.train."""
import json
import os
import subprocess

import pytest

import lnt
from conftest import LNT_BINARY, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"
CONFIG = EXAMPLES / "ledge-lnt.toml"
DEPLOY = SOURCE_DIR / "tests" / "deploy"
QUIET = ["--no-plots", "--no-progress"]


def run(args, **env):
    environment = {k: v for k, v in os.environ.items() if k not in ("LNT_PYTHON_ENVS", "LNT_TRUST_PLUGINS")}
    environment.update(PYTHONPATH=str(EXAMPLES), **env)
    return subprocess.run([LNT_BINARY, *args], capture_output=True, text=True, env=environment)


@pytest.fixture(scope="module")
def ledge_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("ledge")
    trained = run(["train", str(CONFIG), "run.total_steps=800", "env.length=10", f"run.output_dir={out}",
                   "run.name=ledge", *QUIET])
    assert trained.returncode == 0, trained.stdout + trained.stderr
    return out / "ledge"


def test_lnt_train_imports_it_and_records_its_keyword_arguments(ledge_run):
    config = (ledge_run / "config.toml").read_text()
    assert "python = 'ledge:Ledge'" in config and "length = 10" in config and "name = 'ledge:Ledge'" in config
    summary = json.loads((ledge_run / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["env"] == "ledge:Ledge"
    assert summary["idle_eval"]["mean_return"] == -20.0  # the zero action walks off the cliff: -1 a step


def test_a_run_folders_config_imports_it_only_when_named_or_trusted(ledge_run):
    refused = run(["eval", str(ledge_run), "--episodes", "2"])
    assert refused.returncode == 2 and "names Python code (env.python = \"ledge:Ledge\")" in refused.stderr
    named = run(["eval", str(ledge_run), "--episodes", "2"], LNT_PYTHON_ENVS="ledge:Ledge")
    assert named.returncode == 0 and "deployed policy: mean return" in named.stdout, named.stderr
    trusted = run(["--trust-plugins", "eval", str(ledge_run), "--episodes", "2"])
    assert trusted.returncode == 0, trusted.stderr


def test_its_export_runs_in_onnx_runtime(ledge_run, tmp_path):
    exported = run(["--trust-plugins", "export", str(ledge_run), "--out", str(tmp_path / "export")])
    assert exported.returncode == 0, exported.stderr
    if not (DEPLOY / "node_modules" / "onnxruntime-node" / "package.json").exists():
        pytest.skip("onnxruntime-node is not installed in tests/deploy: run scripts/setup.sh")
    checked = subprocess.run(["node", str(DEPLOY / "run_onnx.js"), str(tmp_path / "export")],
                             env={**os.environ, "NODE_PATH": str(DEPLOY / "node_modules")}, capture_output=True,
                             text=True)
    assert checked.returncode == 0, checked.stdout + checked.stderr


def test_check_env_takes_its_import_path():
    checked = run(["check-env", "ledge:Ledge", "--steps", "300"])
    assert checked.returncode == 0 and "ledge:Ledge: conforms" in checked.stdout, checked.stdout + checked.stderr
    missing = run(["check-env", "ledge:Nowhere"])
    assert missing.returncode == 2 and "env.python = \"ledge:Nowhere\"" in missing.stderr


def test_a_sweep_over_two_seeds_and_its_keyword_argument(tmp_path):
    swept = run(["sweep", str(CONFIG), "--seeds", "2", "--jobs", "2", "--set", "run.total_steps=400", "--grid",
                 "env.length=6,10", "--out", str(tmp_path / "sweep")])
    assert swept.returncode == 0, swept.stdout + swept.stderr
    for length in (6, 10):
        for seed in (0, 1):
            folder = tmp_path / "sweep" / f"ledge-lnt-length={length}-seed{seed}"
            assert json.loads((folder / "summary.json").read_text())["status"] == "completed"
            assert f"length = {length}\n" in (folder / "config.toml").read_text()
    out_of_range = run(["train", str(CONFIG), "env.length=ten", *QUIET])
    assert out_of_range.returncode == 2 and "env.length" in out_of_range.stderr


def test_lnt_train_in_python_imports_it_too(tmp_path):
    result = lnt.train({"env": {"python": "ledge:Ledge", "length": 6}, "run": {"total_steps": 300}},
                       run_dir=tmp_path / "ledge", progress=False, plots=False)
    assert result.status == "completed" and result.summary["env"] == "ledge:Ledge"
    assert "length = 6\n" in (tmp_path / "ledge" / "config.toml").read_text()
