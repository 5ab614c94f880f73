"""lnt from Python: Leave No Trace training in lnt's C++ core, lnt's environments
with the Gymnasium API, Python environments for lnt, and trained policies.

    import lnt
    result = lnt.train("configs/gridworld4x4-lnt.toml", overrides=["run.total_steps=3000"])
    env = lnt.make("cliff-cheetah")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
"""
from __future__ import annotations

import json
import math
import os
import pathlib
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Optional, Sequence

import sys

from . import _build

__version__ = _build.VERSION

try:
    import numpy as np

    # lnt's symbols are the process's: a plugin (built against lnt::plugin, with no copy of lnt) that
    # lnt loads resolves its calls into this module's copy, the one copy of lnt in the process
    _dlopen_flags = sys.getdlopenflags()
    sys.setdlopenflags(_dlopen_flags | os.RTLD_GLOBAL)
    try:
        from . import _lnt
    finally:
        sys.setdlopenflags(_dlopen_flags)
    from ._lnt import AbortMonitor, EnvironmentError, Policy, RunContext, UserError
except ImportError as _error:
    _running = f"{sys.version_info.major}.{sys.version_info.minor}"
    raise ImportError(
        f"lnt's module was built for {_build.PYTHON} (Python {_build.PYTHON_VERSION}), with its numpy; this is "
        f"{sys.executable} (Python {_running}), where importing it failed ({_error}): run lnt with "
        f"{_build.PYTHON}, or build it for this interpreter (cmake -DPython_EXECUTABLE={sys.executable})") from _error

# the package's own copy of the plot script, for plots=True
_lnt.set_share_dir(str(pathlib.Path(__file__).resolve().parent / "share"))
# the plugins LNT_PLUGINS lists (A.so:B.so), as the lnt binary loads them
_lnt.load_plugins_from_environment()


def load_plugin(path) -> None:
    """Load an lnt plugin (a shared library defining LNT_PLUGIN: its environments and algorithms), as
    `lnt --plugin PATH`; once per file. A run folder of its environment then loads (lnt.Policy.load)."""
    _lnt.load_plugin(str(path))


def trust_plugins(trust: bool = True) -> None:
    """Let the plugins a run folder records (plugins.txt) load without being named (`--trust-plugins`)."""
    _lnt.trust_recorded_plugins(bool(trust))

__all__ = ["AbortMonitor", "Box", "Callback", "Discrete", "Env", "EnvironmentError", "Policy", "RunContext",
           "Evaluation", "RunResult", "SafetyWrapper", "StopOnReturn", "SweepResult", "UserError", "check_environment",
           "configs", "envs", "evaluate", "export", "load_plugin", "make", "sweep", "trust_plugins", "register_env", "resume",
           "train"]


def configs() -> pathlib.Path:
    """The folder of the configs bundled with lnt (configs/*.toml; its sibling experiments/ holds the
    experiment files): lnt.train(lnt.configs() / "gridworld4x4-lnt.toml")."""
    return pathlib.Path(__file__).resolve().parent / "share" / "configs"

try:  # a gymnasium.Env when Gymnasium is there; the same API without it
    import gymnasium as _gym
    _EnvBase: type = _gym.Env
except ImportError:  # Debian 12 has no gymnasium
    _gym = None
    _EnvBase = object


class Discrete:
    """The actions {0, ..., n - 1}."""

    def __init__(self, n: int, seed: Optional[int] = None):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self._rng = np.random.default_rng(seed)

    def sample(self) -> int:
        return int(self._rng.integers(self.n))

    def contains(self, x) -> bool:
        return isinstance(x, (int, np.integer)) and 0 <= int(x) < self.n

    def __repr__(self) -> str:
        return f"Discrete({self.n})"


class Box:
    """Float32 vectors between `low` and `high` (bounds may be infinite)."""

    def __init__(self, low, high, seed: Optional[int] = None):
        self.low = np.asarray(low, dtype=np.float32)
        self.high = np.asarray(high, dtype=np.float32)
        self.shape = self.low.shape
        self.dtype = np.dtype(np.float32)
        self._rng = np.random.default_rng(seed)

    def sample(self) -> np.ndarray:
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(low, high).astype(np.float32)

    def contains(self, x) -> bool:
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.shape[0]})"


def _space(d: dict):
    return Discrete(d["n"]) if d["kind"] == "discrete" else Box(d["low"], d["high"])


class Env(_EnvBase):
    """One of lnt's registered environments with the Gymnasium API. `truncated` comes
    from the task's horizon T; `info` holds reset_reward, reset_done, irreversible, cost
    and success. Every observation is a fresh float32 array; step_into writes into yours."""

    metadata: dict = {"render_modes": []}

    def __init__(self, name: str, horizon: int = 0):
        self._env = _lnt.LntEnv(name, horizon)
        self.name = name
        self.horizon = self._env.horizon()
        self.observation_space = _space(self._env.observation_space())
        self.action_space = _space(self._env.action_space())

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        return self._env.reset(seed)

    def step(self, action):
        return self._env.step(action)

    def step_into(self, action, out: np.ndarray):
        """step() writing the observation into `out` (float32, C order); returns
        (reward, terminated, truncated, info)."""
        return self._env.step_into(action, out)

    def close(self):
        pass

    def __repr__(self) -> str:
        return f"lnt.Env({self.name!r})"


def make(name: str, horizon: int = 0) -> Env:
    """An lnt environment by its registered name (lnt.envs() lists them)."""
    return Env(name, horizon)


def envs() -> list:
    """The registered environments' names."""
    return list(_lnt.env_names())


def register_env(name: str, factory: Callable[[], Any], horizon: int,
                 reset_rewards: Sequence[tuple] = (), description: str = "",
                 starts_in_reset_set: bool = True) -> None:
    """Add a Python environment to lnt: `factory()` returns an object with the Gymnasium
    API whose step() info holds 'reset_reward' (and optionally 'reset_done',
    'irreversible', 'cost', 'success'); get_state()/set_state(list) make runs resumable.
    `reset_rewards`: (name, lowest per step, value reset_done implies it is above) for each
    reset reward; empty: one, in [-1, 0], reset_done above -0.3. `starts_in_reset_set`: a first
    idle step from reset() is in the reset set, at a reset reward no lower than any state outside
    it earns (lnt.check_environment tests it; a randomised start in the reset set passes)."""
    _lnt.register_env(name, factory, int(horizon), [tuple(r) for r in reset_rewards], description,
                      starts_in_reset_set)


def check_environment(name: str, steps: int = 10000) -> list:
    """lnt's conformance checks of a registered environment: each problem in words."""
    return list(_lnt.check_environment(name, steps))


@dataclass(frozen=True)
class RunResult:
    """A run: its folder and what its summary.json says (all of it in `summary`)."""
    folder: pathlib.Path
    status: str
    env_steps: int
    episodes: int
    hard_resets: int
    early_aborts: int
    eval_return: float
    eval_success: float
    idle_return: Optional[float]
    summary: dict = field(repr=False)

    def as_dict(self) -> dict:
        return dict(self.summary)


def _result(folder: str, summary_text: str) -> RunResult:
    s = json.loads(summary_text)
    c = s["counters"]
    idle = s.get("idle_eval")
    return RunResult(folder=pathlib.Path(folder), status=s["status"], env_steps=c["env_steps"],
                     episodes=c["episodes"], hard_resets=c["hard_resets"], early_aborts=c["early_aborts"],
                     eval_return=s["final_eval"]["mean_return"], eval_success=s["final_eval"]["success_rate"],
                     idle_return=idle["mean_return"] if idle else None, summary=s)


class Callback:
    """A run's callback, for lnt.train(..., callbacks=[...]) and lnt.resume: define any of these
    methods (a method a callback lacks is never called; on_step, called at every env step, costs
    the run a Python call per step only when it is there). Each gets `run`, an lnt.RunContext
    (folder, resumed, env_steps, episodes, hard_resets, counters, evaluation, request_checkpoint()),
    valid during the call. A method that returns False stops the run after the episode (status
    "stopped", checkpointed); None or True goes on. An exception it raises ends the run (status
    "failed", with its summary) and is raised as it was. Within an episode the calls come as
    on_step..., on_evaluation (if one ran), on_episode, on_checkpoint (if one was written).
    state() returns what the callback must remember across a resume (JSON-able), kept in each
    checkpoint and given back to load_state() when the run is resumed with the same callbacks.

        on_run_start(run)              once per process (a resumed run's too)
        on_step(run, step)             step: env_step, episode, phase, observation, action, reward,
                                       terminated, info (as Env.step's: reset_reward, reset_done,
                                       irreversible, cost, success, simulation_failure), and
                                       next_observation (not after a failed step)
        on_evaluation(run, evaluation) evaluation: episodes, mean_return, success_rate, irreversible_rate
        on_episode(run, record)        record: episode, forward_steps, reset_steps, forward_return,
                                       early_abort, terminated, reset_attempted, reset_succeeded,
                                       hard_reset, simulation_failure
        on_checkpoint(run)             after each checkpoint is written
        on_run_end(run, summary)       once per process, with summary.json's content

    The class has none of them itself: an object of any class with some of them will do."""


class StopOnReturn(Callback):
    """Stop the run once the mean deployed return of the last `last_k` periodic evaluations is at
    least `threshold` (lnt::StopOnReturn in C++)."""

    def __init__(self, threshold: float, last_k: int = 5):
        if last_k < 1:
            raise ValueError(f"StopOnReturn: last_k must be at least 1, got {last_k}")
        self.threshold, self.last_k, self.returns = threshold, last_k, []

    def on_evaluation(self, run, evaluation):
        self.returns = (self.returns + [evaluation["mean_return"]])[-self.last_k:]
        return not (len(self.returns) == self.last_k and sum(self.returns) / self.last_k >= self.threshold)

    def state(self):
        return {"returns": self.returns}

    def load_state(self, state):
        self.returns = list(state["returns"])


def train(config, overrides: Sequence[str] = (), env: Optional[str] = None,
          run_dir=None, progress: bool = True, plots: bool = True, overwrite: bool = False,
          callbacks: Sequence[Any] = ()) -> RunResult:
    """Train from a TOML config file (or a dict of its sections: {"env": {"name": "gridworld-4x4"}, ...})
    with key=value overrides, as `lnt train`, which it
    follows in its defaults too: progress lines on stderr (`progress`) and the run's plots
    (`plots`); lnt.configs() is the folder of the bundled configs. `env` sets
    env.name; `run_dir` the run folder (run.output_dir and run.name). The run goes on in
    C++ with the GIL released; Ctrl-C stops it with its checkpoint and summary written,
    then raises KeyboardInterrupt (lnt.resume continues it); with a Python environment,
    at once from inside its call, the run keeping its last periodic checkpoint. Bad input raises
    lnt.UserError with the message `lnt train` prints. A Python environment's exception is
    raised as it was, a value it returned that is not finite as lnt.EnvironmentError (naming
    the field, its index and the env step), each after the run folder and its summary
    (status "failed") are written. `overwrite`: reuse a run folder
    that already holds a run (`lnt train --overwrite`). `callbacks`: objects called on each step,
    evaluation, episode and checkpoint (see lnt.Callback); with none, the run never takes the GIL
    for them."""
    file, text, extra = _config_source(config, overrides, run_dir)
    if env is not None:
        extra.append(f"env.name={env}")
    folder, summary, _ = _lnt.train(file, extra, progress, plots, overwrite, list(callbacks), text)
    return _result(folder, summary)


@dataclass(frozen=True)
class Evaluation:
    """A deployed evaluation: the mean return with its 95% interval (a bootstrap of the episodes' returns,
    10,000 resamples, seed 0), success and irreversible rates, and the idle policy's (the zero action)
    mean return on the same episodes."""
    episodes: int
    mean_return: float
    interval: tuple
    success_rate: float
    irreversible_rate: float
    idle_return: float
    returns: list = field(repr=False)


def _interval(returns, level: float = 0.95, resamples: int = 10_000) -> tuple:
    r = np.asarray(returns, dtype=np.float64)
    if len(r) < 2:
        return (float(r.mean()), float(r.mean())) if len(r) else (math.nan, math.nan)
    means = r[np.random.default_rng(0).integers(len(r), size=(resamples, len(r)))].mean(axis=1)
    low, high = np.quantile(means, [(1 - level) / 2, (1 + level) / 2])
    return float(low), float(high)


def evaluate(target, episodes: int = 20, *, env: Optional[str] = None, horizon: int = 0,
             seed: int = 0) -> Evaluation:
    """The deployed evaluation of a run folder's forward policy (on the episodes of the run's own
    evaluations, as `lnt eval`), or of a policy (a callable observation -> action, or an lnt.Policy) on
    the registered environment `env` (`horizon` 0: its own; episode e from the start of seed + e),
    beside the idle policy's on the same episodes."""
    if isinstance(target, (str, pathlib.Path)):
        deployed, idle = _lnt.evaluate_run(str(target), int(episodes))
    else:
        policy = target.act if isinstance(target, Policy) else target
        if env is None:
            raise UserError("lnt.evaluate(policy, ...): name the environment it acts in (env=...)")
        deployed, idle = _lnt.evaluate_policy(policy, env, int(horizon), int(episodes), int(seed))
    return Evaluation(episodes=deployed["episodes"], mean_return=deployed["mean_return"],
                      interval=_interval(deployed["returns"]), success_rate=deployed["success_rate"],
                      irreversible_rate=deployed["irreversible_rate"], idle_return=idle["mean_return"],
                      returns=list(deployed["returns"]))


def export(run_dir, out=None) -> list:
    """`lnt export`: the run folder's policies and abort test as ONNX models with export.json and
    check.json, into `out` (default: the run folder's export/); returns the files written."""
    return [pathlib.Path(f) for f in _lnt.export_run(str(run_dir), "" if out is None else str(out))]


@dataclass(frozen=True)
class SweepResult:
    """A sweep: its folder, its table (its table.txt) and what its report printed."""
    folder: pathlib.Path
    table: str
    report: str = field(repr=False)


def sweep(configs, overrides: Sequence[str] = (), *, grid: Sequence[str] = (), seeds: int = 0, tier: str = "",
          out=None, overwrite: bool = False, progress: bool = False) -> SweepResult:
    """`lnt sweep` in this process: config files (or one experiment file at `tier`) x `grid` axes
    ("key=v1,v2") x seeds 0..seeds-1 (0: the experiment's, 3 for configs), one run after the other, with
    lnt sweep's folder, plan, table, JSON and figures. A run finished before is kept, a stopped one
    resumed; a Python environment registered in this process may be used."""
    if isinstance(configs, (str, pathlib.Path)):
        configs = [configs]
    folder, report = _lnt.sweep([str(c) for c in configs], list(overrides), list(grid), int(seeds), tier,
                                "" if out is None else str(out), overwrite, progress)
    folder = pathlib.Path(folder)
    return SweepResult(folder=folder, table=(folder / "table.txt").read_text(), report=report)


def _config_source(config, overrides: Sequence[str], run_dir) -> tuple:
    """(file, TOML text, overrides) of a config file or dict, run_dir as run.output_dir and run.name."""
    extra, text = list(overrides), ""
    if isinstance(config, Mapping):
        text, config = _toml_text(config), "the config dict"
    if run_dir is not None:
        run_dir = pathlib.Path(run_dir).absolute()
        extra += [f"run.output_dir={run_dir.parent}", f"run.name={run_dir.name}"]
    return str(config), text, extra


class SafetyWrapper(_EnvBase):
    """Leave No Trace around your own forward learner (the paper's SafetyWrapper), with the Gymnasium API.

    The config (a TOML file or a dict, as lnt.train takes) names the environment and lnt's reset agent
    ([reset], [lnt]); its [agent] is not used. Each step() proposes your learner's action: the reset
    agent's critics veto it under the abort rule (an early abort), the wrapper runs the reset phase and
    its learning, counts reset attempts and calls hard resets, and returns what your learner should see:

    - an action taken: (obs, reward, terminated, truncated, info), truncated at the horizon;
    - an early abort under lnt.protocol = "lnt": truncated at the observation where it was vetoed, with
      reward 0; info["executed"] is False and the step should not be stored (it was never taken);
    - an early abort under lnt.protocol = "paper": the paper's transition, where the reset phase (or a hard
      reset) left the system, with its last step's reward, not done (info["teleported"]): go on stepping.

    info also holds "early_abort", "reset_steps" (of this step), "hard_reset", and the step's
    reset_reward, reset_done, irreversible, cost and success. reset() gives where the next episode
    starts (the reset phase ran already); the wrapper ends episodes itself, so reset() inside one is an
    error. It is an lnt run: its folder (run_dir, or the config's run.output_dir and run.name) gets
    config.toml, progress.csv, phases.csv, the reset agent's checkpoints and, at close(), summary.json;
    `policy` (observation -> action, your learner's greedy one) is evaluated every run.eval_every_steps
    as lnt train evaluates its own. The run ends at run.total_steps (`ended`) or at close();
    `resume=run_dir` goes on from its last checkpoint (restore your own learner yourself)."""

    metadata: dict = {"render_modes": []}

    def __init__(self, config, overrides: Sequence[str] = (), *, env: Optional[str] = None,
                 policy: Optional[Callable[[Any], Any]] = None, run_dir=None, overwrite: bool = False,
                 resume=None, callbacks: Sequence[Any] = ()):
        file, text, extra = _config_source(config, overrides, run_dir)
        if env is not None:
            extra.append(f"env.name={env}")
        self._wrapper = _lnt.SafetyWrapper(file, text, extra, policy, overwrite,
                                           "" if resume is None else str(resume), list(callbacks))
        self.observation_space = _space(self._wrapper.observation_space())
        self.action_space = _space(self._wrapper.action_space())
        self.result: Optional[RunResult] = None

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Where the next forward episode starts, and {} (`seed` is not used: the run draws its starts)."""
        return self._wrapper.reset(), {}

    def step(self, action):
        return self._wrapper.step(action)

    @property
    def counters(self) -> dict:
        """The run's counters now: env_steps (both phases), early_aborts, reset_steps, hard_resets, ..."""
        return json.loads(self._wrapper.counters())

    @property
    def ended(self) -> bool:
        """Whether the run has ended, or ends at this episode's end (run.total_steps reached)."""
        return self._wrapper.ended()

    @property
    def folder(self) -> pathlib.Path:
        return pathlib.Path(self._wrapper.folder())

    def close(self) -> RunResult:
        """End the run and write its summary (at an episode's end with a checkpoint to resume from; inside
        one, the last periodic checkpoint is kept); returns it, again at later calls."""
        if self.result is None:
            folder, summary, _ = self._wrapper.close()
            self.result = _result(folder, summary)
        return self.result

    def __repr__(self) -> str:
        return f"lnt.SafetyWrapper({str(self.folder)!r})"


def _toml_value(value, where: str) -> str:
    """A value of a config dict in TOML syntax: a bool, a number, a string or a list of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, where) for v in value) + "]"
    raise UserError(f"config dict: {where} is a {type(value).__name__}; give a bool, number, string or list")


def _toml_text(config: Mapping, prefix: str = "") -> str:
    """A config dict ({"run": {"total_steps": 3000}, "env": {"name": ...}}) as TOML text: each
    dict a table, each other value a key of it."""
    lines, tables = [], []
    for key, value in config.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            tables.append(_toml_text(value, name + "."))
        elif not prefix:
            raise UserError(f"config dict: '{key}' must be a section (a dict), as [{key}] is in a config file")
        else:
            lines.append(f"{json.dumps(str(key))} = {_toml_value(value, name)}")
    head = f"[{prefix[:-1]}]\n" if prefix and lines else ""
    return head + "".join(line + "\n" for line in lines) + "".join(tables)


def resume(run_dir, overrides: Sequence[str] = (), progress: bool = True, plots: bool = True,
           callbacks: Sequence[Any] = ()) -> RunResult:
    """Continue the run in `run_dir` from its last checkpoint (overrides: a larger
    run.total_steps, say), as `lnt train --resume`; `callbacks` given as to lnt.train get back the
    state their checkpoint kept."""
    folder, summary, _ = _lnt.resume(str(run_dir), list(overrides), progress, plots, list(callbacks))
    return _result(folder, summary)
