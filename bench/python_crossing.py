"""The cost of crossing between Python and lnt's C++: steps per second of
(1) lnt.make("cliff-cheetah") driven from a Python loop, with step() and with
step_into(), against lnt's C++ loop over the same environment and actions; and
(2) the trainer's loop on a trivial pure-Python environment (the Python corridor)
against the same loop on the 4x4 gridworld in C++, with no learning updates
(learning_starts past the budget), so that the environment's cost shows.
Usage: PYTHONPATH=build/python python3 bench/python_crossing.py OUT.json"""
import json
import pathlib
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "examples" / "python"))
import lnt  # noqa: E402
from corridor import register  # noqa: E402

STEPS = 20000


def python_loop(step_into):
    env = lnt.make("cliff-cheetah")
    actions = np.zeros((STEPS, 6), dtype=np.float32)
    obs, _ = env.reset(seed=0)
    out = np.empty_like(obs)
    start = time.perf_counter()
    for a in actions:
        if step_into:
            env.step_into(a, out)
        else:
            env.step(a)
    return STEPS / (time.perf_counter() - start)


def cpp_loop():
    actions = np.zeros((STEPS, 6), dtype=np.float32)
    start = time.perf_counter()
    lnt._lnt.cpp_rollout("cliff-cheetah", 0, actions)
    return STEPS / (time.perf_counter() - start)


def trainer_loop(env, folder):
    idle = ["lnt.mode=status_quo", "run.total_steps=50000", "run.eval_every_steps=0", "run.eval_episodes=1",
            "forward.learning_starts=100000", "forward.buffer_size=100000", "run.checkpoint_every_steps=0"]
    r = lnt.train(ROOT / "examples" / "custom_env" / "corridor-lnt.toml", idle, env=env, run_dir=folder, overwrite=True)
    return r.summary["env_steps_per_second"]


def main(out):
    best = lambda f, *a: max(f(*a) for _ in range(3))  # noqa: E731  the best of 3: the machine is shared
    with tempfile.TemporaryDirectory() as tmp:
        results = {
            "cliff_cheetah_python_step": best(python_loop, False),
            "cliff_cheetah_python_step_into": best(python_loop, True),
            "cliff_cheetah_cpp_loop": best(cpp_loop),
            "trainer_python_corridor": best(trainer_loop, register(), pathlib.Path(tmp) / "py"),
            "trainer_cpp_gridworld4x4": best(trainer_loop, "gridworld-4x4", pathlib.Path(tmp) / "cpp"),
        }
    results = {k: round(v, 1) for k, v in results.items()}
    pathlib.Path(out).write_text(json.dumps(results, indent=1) + "\n")
    for k, v in results.items():
        print(f"{k:<34}{v:>12,.1f} steps/s")


if __name__ == "__main__":
    main(sys.argv[1])
