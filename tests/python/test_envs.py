"""lnt's environments from Python: the Gymnasium API, fresh arrays, seeds, errors, and
the same trajectories as lnt's C++ loop."""
import numpy as np
import pytest

import lnt

BUILT_IN = [name for name in lnt.envs()]


def test_every_built_in_task_is_there():
    for name in ["gridworld-4x4", "pendulum", "cliff-cheetah", "cliff-walker", "pusher", "peg-insertion",
                 "bipedal-walker", "hopper"]:
        assert name in BUILT_IN


@pytest.mark.parametrize("name", BUILT_IN)
def test_spaces_dtypes_and_info(name):
    env = lnt.make(name)
    obs, info = env.reset(seed=0)
    assert obs.dtype == np.float32 and obs.shape == env.observation_space.shape
    assert info == {}
    if isinstance(env.action_space, lnt.Discrete):
        assert env.action_space.n > 1 and env.action_space.dtype == np.int64
    else:
        assert env.action_space.dtype == np.float32 and env.action_space.low.shape == env.action_space.shape
    obs2, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert obs2.dtype == np.float32 and isinstance(reward, float)
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert {"reset_reward", "reset_done", "irreversible", "cost", "success"} <= set(info)
    # fresh arrays: a replay buffer of (s, s') must not hold one buffer twice
    assert not np.shares_memory(obs, obs2)


@pytest.mark.parametrize("name", BUILT_IN)
def test_the_same_trajectory_as_the_cpp_loop(name):
    env = lnt.make(name)
    env.action_space._rng = np.random.default_rng(5)
    actions = np.array([env.action_space.sample() for _ in range(40)], dtype=np.float32)
    observations, rewards, reset_rewards = lnt._lnt.cpp_rollout(name, 11, actions)
    obs, _ = env.reset(seed=11)
    assert np.array_equal(obs, observations[0])
    for t, a in enumerate(actions):
        obs, reward, _, _, info = env.step(int(a) if isinstance(env.action_space, lnt.Discrete) else a)
        assert np.array_equal(obs, observations[t + 1]), f"{name}: step {t}"
        assert reward == rewards[t] and info["reset_reward"] == reset_rewards[t]


def test_seeded_resets_repeat_and_truncation_comes_from_the_horizon():
    env = lnt.make("pendulum")
    first, _ = env.reset(seed=3)
    again, _ = env.reset(seed=3)
    other, _ = env.reset(seed=4)
    assert np.array_equal(first, again) and not np.array_equal(first, other)
    env.reset(seed=0)
    truncated = [env.step(np.zeros(1, dtype=np.float32))[3] for _ in range(env.horizon)]
    assert truncated == [False] * (env.horizon - 1) + [True]


def test_a_wrong_action_raises_value_error():
    cheetah, grid = lnt.make("cliff-cheetah"), lnt.make("gridworld-4x4")
    cheetah.reset(seed=0)
    grid.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(6,\)"):
        cheetah.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"not in \[0, 4\)"):
        grid.step(4)
    with pytest.raises(lnt.UserError, match="unknown environment 'nowhere'"):
        lnt.make("nowhere")


def test_step_into_writes_the_callers_array():
    env = lnt.make("cliff-cheetah")
    obs, _ = env.reset(seed=1)
    out = np.empty_like(obs)
    reward, terminated, truncated, info = env.step_into(np.zeros(6, dtype=np.float32), out)
    reference = lnt.make("cliff-cheetah")
    reference.reset(seed=1)
    assert np.array_equal(out, reference.step(np.zeros(6, dtype=np.float32))[0])
    with pytest.raises(ValueError, match="out has 3 values"):
        env.step_into(np.zeros(6, dtype=np.float32), np.empty(3, dtype=np.float32))
    # never into a converted copy the caller does not see
    with pytest.raises(ValueError, match="float32"):
        env.step_into(np.zeros(6, dtype=np.float32), np.empty(obs.shape, dtype=np.float64))
    with pytest.raises(ValueError, match="must be an integer"):
        lnt.make("gridworld-4x4").step(1.7)
