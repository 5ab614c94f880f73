"""lnt.train from Python: the typed result, lnt's messages, a Python environment
trained with Leave No Trace, its exceptions, the GIL, Ctrl-C, policies, and torch."""
import json
import os
import pathlib
import signal
import subprocess
import sys
import threading
import time
import traceback

import numpy as np
import pytest

import lnt
from conftest import LNT_BINARY, SOURCE_DIR

GRID = SOURCE_DIR / "configs" / "gridworld4x4-lnt.toml"


def test_train_returns_the_run_and_its_summary(tmp_path):
    result = lnt.train(GRID, ["run.total_steps=1500"], run_dir=tmp_path / "grid", plots=True)
    assert result.folder == tmp_path / "grid" and result.status == "completed"
    assert result.env_steps >= 1500 and result.episodes > 0
    summary = json.loads((tmp_path / "grid" / "summary.json").read_text())
    assert result.as_dict() == summary and result.hard_resets == summary["counters"]["hard_resets"]
    assert result.idle_return == summary["idle_eval"]["mean_return"]
    assert (tmp_path / "grid" / "plots" / "training.png").exists()  # the package's own plot script
    # the policies it learnt, from Python
    policy, monitor = lnt.Policy.load(str(result.folder)), lnt.AbortMonitor.load(str(result.folder))
    obs, _ = lnt.make("gridworld-4x4").reset(seed=0)
    assert policy.act(obs) in range(4)
    assert monitor.q_values(obs, 1).shape == (monitor.ensemble_size,)
    assert monitor.should_abort(obs, 1) == bool(
        {"realistic": np.mean, "optimistic": np.max, "pessimistic": np.min}[monitor.rule](
            monitor.q_values(obs, 1).astype(np.float64)) < monitor.q_min)
    resumed = lnt.resume(result.folder, ["run.total_steps=2500"])
    assert resumed.env_steps >= 2500 and resumed.summary["resumed"]


def test_train_takes_a_dict_of_sections_as_it_takes_a_config_file(tmp_path):
    import tomllib
    config = tomllib.loads(GRID.read_text())  # the same config, as a dict
    config["run"]["total_steps"] = 800
    quiet = dict(plots=False, progress=False)
    from_dict = lnt.train(config, ["lnt.parallel_updates=false"], run_dir=tmp_path / "dict", **quiet)
    from_file = lnt.train(GRID, ["run.total_steps=800", "lnt.parallel_updates=false"], run_dir=tmp_path / "file",
                          **quiet)
    assert from_dict.status == "completed" and from_dict.env_steps >= 800
    assert from_dict.summary["counters"] == from_file.summary["counters"]
    # the run folder holds the resolved config: it resumes as any run does
    assert lnt.resume(from_dict.folder, ["run.total_steps=1200"], **quiet).env_steps >= 1200
    config["run"]["total_step"] = 5
    with pytest.raises(lnt.UserError) as caught:
        lnt.train(config, run_dir=tmp_path / "bad", **quiet)
    assert "total_step" in str(caught.value) and "the config dict" in str(caught.value)
    with pytest.raises(lnt.UserError, match="must be a section"):
        lnt.train({"total_steps": 5}, run_dir=tmp_path / "bad", **quiet)
    with pytest.raises(lnt.UserError, match="run.total_steps is a dict|run.total_steps is a set"):
        lnt.train({"run": {"total_steps": {1}}}, run_dir=tmp_path / "bad", **quiet)
    assert not (tmp_path / "bad").exists()


def test_a_policy_acts_on_a_batch_as_on_each_of_its_observations(tmp_path):
    grid = lnt.train(GRID, ["run.total_steps=600"], run_dir=tmp_path / "grid", plots=False, progress=False)
    pendulum = lnt.train(SOURCE_DIR / "configs" / "pendulum-sac.toml",
                         ["run.total_steps=300", "forward.learning_starts=100", "forward.hidden=[16,16]"],
                         run_dir=tmp_path / "pendulum", plots=False, progress=False)
    for result, task in ((grid, "gridworld-4x4"), (pendulum, "pendulum")):
        policy, env = lnt.Policy.load(str(result.folder)), lnt.make(task)
        batch = np.stack([env.reset(seed=seed)[0] for seed in range(5)])
        actions = policy.act(batch)
        assert len(actions) == 5
        for row, action in zip(batch, actions):
            assert np.array_equal(np.asarray(policy.act(row)), np.asarray(action))
    with pytest.raises(ValueError, match="2-d"):
        policy.act(np.zeros((2, 2, 3), dtype=np.float32))


def test_a_bad_override_raises_the_message_lnt_prints(tmp_path):
    with pytest.raises(lnt.UserError) as caught:
        lnt.train(GRID, ["lnt.abort_rule=sometimes"], run_dir=tmp_path / "bad")
    cli = subprocess.run([LNT_BINARY, "train", str(GRID), "lnt.abort_rule=sometimes"], capture_output=True, text=True)
    assert cli.returncode == 2
    assert cli.stderr.strip() == "error: " + str(caught.value)
    assert isinstance(caught.value, ValueError)
    assert not (tmp_path / "bad").exists()


def test_a_python_environment_trains_leave_no_trace_with_fewer_hard_resets(tmp_path):
    import train_corridor
    results = train_corridor.main(tmp_path, 3000)
    lnt_resets = [r.hard_resets for r in results["lnt"]]
    status_quo = [r.hard_resets for r in results["status_quo"]]
    print("hard resets, LNT:", lnt_resets, "status quo:", status_quo)
    assert np.mean(lnt_resets) < 0.5 * np.mean(status_quo)
    assert all(r.status == "completed" for runs in results.values() for r in runs)
    assert lnt.check_environment("py-corridor", 500) == []


class Exploding:
    """A corridor that raises on its 50th step."""

    def __init__(self):
        from corridor import Corridor
        self.inner = Corridor()
        self.observation_space, self.action_space = self.inner.observation_space, self.inner.action_space
        self.steps = 0

    def reset(self, seed=None, options=None):
        return self.inner.reset(seed)

    def step(self, action):
        self.steps += 1
        if self.steps == 50:
            raise RuntimeError("the corridor collapsed")
        return self.inner.step(action)


class NoResetReward(Exploding):
    def step(self, action):
        obs, reward, terminated, truncated, info = self.inner.step(action)
        del info["reset_reward"]
        return obs, reward, terminated, truncated, info


def test_a_python_environments_exception_surfaces_with_its_traceback(tmp_path):
    lnt.register_env("py-exploding", Exploding, horizon=20, starts_in_reset_set=False)
    with pytest.raises(RuntimeError, match="the corridor collapsed") as caught:
        lnt.train(SOURCE_DIR / "examples" / "custom_env" / "corridor-lnt.toml", ["run.total_steps=500"],
                  env="py-exploding", run_dir=tmp_path / "exploding")
    frames = traceback.extract_tb(caught.value.__traceback__)
    assert any(f.name == "step" and f.filename == __file__ for f in frames), frames
    lnt.register_env("py-no-reset-reward", NoResetReward, horizon=20, starts_in_reset_set=False)
    with pytest.raises(lnt.UserError, match="'py-no-reset-reward': the info of step\\(\\) has no 'reset_reward'"):
        lnt.train(SOURCE_DIR / "examples" / "custom_env" / "corridor-lnt.toml", ["run.total_steps=500"],
                  env="py-no-reset-reward", run_dir=tmp_path / "no_reset_reward")


class NanAt352(Exploding):
    """A corridor whose 352nd step returns a NaN observation."""

    def step(self, action):
        self.steps += 1
        obs, reward, terminated, truncated, info = self.inner.step(action)
        if self.steps == 352:
            obs = np.full_like(obs, np.nan)
        return obs, reward, terminated, truncated, info


def test_a_nan_observation_stops_the_run_at_its_step_or_is_counted(tmp_path):
    lnt.register_env("py-nan-at-352", NanAt352, horizon=20, starts_in_reset_set=False)
    config = SOURCE_DIR / "examples" / "custom_env" / "corridor-lnt.toml"
    common = ["run.total_steps=600", "run.check_env=false"]
    with pytest.raises(lnt.EnvironmentError, match=r"env step 352 \(.*observation\[0\] is nan") as caught:
        lnt.train(config, common, env="py-nan-at-352", run_dir=tmp_path / "stopped")
    assert "learning rate" not in str(caught.value)
    summary = json.loads((tmp_path / "stopped" / "summary.json").read_text())
    assert summary["status"] == "failed" and "observation[0] is nan" in summary["message"]
    assert summary["counters"]["env_steps"] == 351
    counted = lnt.train(config, common + ["run.non_finite=simulation_failure"], env="py-nan-at-352",
                        run_dir=tmp_path / "counted")
    assert counted.status == "completed" and counted.summary["counters"]["simulation_failures"] == 1


def test_the_gil_is_released_while_training(tmp_path):
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.01)

    thread = threading.Thread(target=tick)
    thread.start()
    started = time.monotonic()
    lnt.train(GRID, ["run.total_steps=6000"], run_dir=tmp_path / "gil")
    took = time.monotonic() - started
    stop.set()
    thread.join()
    during = [t for t in ticks if started <= t <= started + took]
    print(f"training took {took:.2f} s; the other thread ticked {len(during)} times meanwhile")
    assert len(during) > 0.3 * took / 0.01


CTRL_C = """
import sys, lnt
try:
    lnt.train(sys.argv[1], ["run.total_steps=2000000"], run_dir=sys.argv[2])
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
"""


def test_ctrl_c_leaves_a_resumable_run(tmp_path):
    run = tmp_path / "stopped"
    child = subprocess.Popen([sys.executable, "-c", CTRL_C, str(GRID), str(run)], stdout=subprocess.PIPE, text=True,
                             env=dict(os.environ))
    deadline = time.monotonic() + 60
    while not (run / "progress.csv").exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    out, _ = child.communicate(timeout=120)
    assert child.returncode == 0 and "KeyboardInterrupt" in out
    summary = json.loads((run / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    steps = summary["counters"]["env_steps"]
    resumed = lnt.resume(run, [f"run.total_steps={steps + 500}"])
    assert resumed.status == "completed" and resumed.env_steps >= steps + 500


@pytest.mark.parametrize("order", [["torch", "lnt"], ["lnt", "torch"]])
def test_torch_and_lnt_in_one_process(order):
    code = "; ".join(f"import {m}" for m in order) + (
        "; print(float(torch.ones(3).sum()), lnt.make('pendulum').reset(seed=0)[0].shape)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=dict(os.environ))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "3.0 (3,)"


def test_the_package_tells_its_version_and_bundles_its_configs():
    cli = subprocess.run([LNT_BINARY, "--version"], capture_output=True, text=True)
    assert cli.stdout.strip() == f"lnt {lnt.__version__}"
    assert (lnt.configs() / "gridworld4x4-lnt.toml").exists()
    assert (lnt.configs().parent / "experiments" / "lnt-claim.toml").exists()
    import inspect
    defaults = inspect.signature(lnt.train).parameters
    assert defaults["plots"].default is True and defaults["progress"].default is True  # as the CLI


def test_another_interpreter_is_told_which_one_lnt_was_built_for():
    import shutil
    from lnt import _build
    others = [p for p in (shutil.which("python3"), "/usr/local/bin/python3")
              if p and os.path.realpath(p) != os.path.realpath(_build.PYTHON) and os.path.exists(p)]
    probe = None
    for python in others:  # one without the numpy of the interpreter lnt was built for
        if subprocess.run([python, "-c", "import numpy"], capture_output=True).returncode != 0:
            probe = python
            break
    if probe is None:
        pytest.skip("no other python3 without numpy on this machine")
    env = dict(os.environ, PYTHONPATH=str(pathlib.Path(lnt.__file__).resolve().parent.parent))
    out = subprocess.run([probe, "-c", "import lnt"], capture_output=True, text=True, env=env)
    assert out.returncode != 0
    assert f"built for {_build.PYTHON}" in out.stderr and "-DPython_EXECUTABLE=" in out.stderr, out.stderr
