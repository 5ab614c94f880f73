"""lnt.SafetyWrapper around a learner that is not lnt's: an SB3-shaped loop of this file's own (tabular
Q-learning) on the 4x4 gridworld calls at most half the hard resets with the wrapper that it calls without,
at the same deployed success; the wrapper's counters are its run folder's summary; what it refuses."""
import json

import numpy as np
import pytest

import lnt
from conftest import SOURCE_DIR

GRID = SOURCE_DIR / "configs" / "gridworld4x4-lnt.toml"


def greedy(q):
    return lambda obs: int(np.argmax(q[int(np.argmax(obs))]))


def learn(env, q, rng, steps=None, until_ended=False):
    """Q-learning, as an SB3 loop steps an env: act, step, learn from what was taken, reset when done.
    Returns (forward steps, episodes that ended)."""
    obs, _ = env.reset()
    taken = ended = 0
    while (env.ended is False) if until_ended else taken < steps:
        s = int(np.argmax(obs))
        eps = max(0.05, 1.0 - taken / 6000)
        a = int(rng.integers(4)) if rng.random() < eps else int(np.argmax(q[s]))
        obs2, r, terminated, truncated, info = env.step(a)
        if info.get("executed", True):  # a vetoed action was never taken: nothing to learn
            taken += 1
            target = r + (0.0 if terminated else 0.99 * q[int(np.argmax(obs2))].max())
            q[s, a] += 0.5 * (target - q[s, a])
        obs = obs2
        if terminated or truncated:
            ended += 1
            if not (until_ended and env.ended):
                obs, _ = env.reset()
    return taken, ended


def deployed_success(q, episodes=20):
    env, wins = lnt.make("gridworld-4x4"), 0
    for e in range(episodes):
        obs, _ = env.reset(seed=1000 + e)
        for _ in range(env.horizon):
            obs, _, terminated, truncated, info = env.step(greedy(q)(obs))
            if info["success"]:
                wins += 1
                break
            if terminated or truncated:
                break
    return wins / episodes


def test_the_wrapper_halves_the_hard_resets_of_a_learner_of_ones_own(tmp_path, seed=0):
    q_wrapped = np.zeros((16, 4))
    env = lnt.SafetyWrapper(GRID, ["run.total_steps=20000", f"run.seed={seed}", "run.eval_every_steps=2000"],
                            policy=greedy(q_wrapped), run_dir=tmp_path / "wrapped")
    taken, _ = learn(env, q_wrapped, np.random.default_rng(seed), until_ended=True)
    counters = env.counters
    result = env.close()
    summary = json.loads((tmp_path / "wrapped" / "summary.json").read_text())
    assert counters == summary["counters"] and result.hard_resets == counters["hard_resets"]
    assert counters["forward_steps"] == taken and counters["early_aborts"] > 0

    # the same loop without it: every episode's end is a hard reset (the status quo)
    q_plain = np.zeros((16, 4))
    _, hard_resets = learn(lnt.make("gridworld-4x4"), q_plain, np.random.default_rng(seed), steps=taken)
    assert counters["hard_resets"] <= 0.5 * hard_resets, (counters, hard_resets)
    assert deployed_success(q_wrapped) >= deployed_success(q_plain) == 1.0


def test_the_wrapper_ends_episodes_itself(tmp_path):
    env = lnt.SafetyWrapper({"env": {"name": "gridworld-4x4"}, "run": {"total_steps": 500}}, run_dir=tmp_path / "w")
    obs, _ = env.reset()
    obs, reward, terminated, truncated, info = env.step(2)
    assert info["executed"] and not (terminated or truncated) and reward == -1.0
    with pytest.raises(lnt.UserError, match="reset\\(\\) in the middle of a forward episode"):
        env.reset()
    result = env.close()
    assert result.status == "stopped" and "closed in the middle of episode 1" in result.summary["message"]
    with pytest.raises(lnt.UserError, match="has ended"):
        env.step(2)
    with pytest.raises(lnt.UserError, match="lnt.hand_back = true needs lnt's forward agent"):
        lnt.SafetyWrapper(GRID, ["lnt.hand_back=true"], run_dir=tmp_path / "refused")


def test_the_pytorch_example_runs_with_and_without_the_wrapper(tmp_path):
    import dqn_safety_wrapper  # examples/python (conftest.py)

    dqn_safety_wrapper.main([str(tmp_path), "1500"])
    runs = json.loads((tmp_path / "runs.json").read_text())
    assert [(r["mode"], r["seed"]) for r in runs] == [(m, s) for m in ("plain", "wrapped") for s in range(3)]
    for r in runs:
        assert r["env_steps"] >= 1500 and r["idle_return"] == -30.0
        if r["mode"] == "wrapped":
            summary = json.loads((tmp_path / f"wrapped-seed{r['seed']}" / "summary.json").read_text())
            assert summary["counters"]["hard_resets"] == r["hard_resets"]
    dqn_safety_wrapper.main(["--table", str(tmp_path)])  # rebuilt from runs.json
    assert (tmp_path / "table.txt").read_text() == dqn_safety_wrapper.table(runs)
