"""Leave No Trace against the status quo on a pure-Python environment, from Python:
3 seeds each on the corridor (corridor.py), the numbers from each run's summary and
progress.csv read with numpy, and one figure. Usage: train_corridor.py OUT_DIR [STEPS]"""
import pathlib
import sys

import numpy as np

import lnt
from corridor import register

HERE = pathlib.Path(__file__).resolve().parent
CONFIG = HERE.parent / "custom_env" / "corridor-lnt.toml"


def main(out, steps):
    env = register()
    results = {}
    for mode in ("lnt", "status_quo"):
        results[mode] = [lnt.train(CONFIG, [f"lnt.mode={mode}", f"run.total_steps={steps}", f"run.seed={seed}"],
                                   env=env, run_dir=out / f"{mode}-seed{seed}") for seed in range(3)]
    lines = [f"{'mode':<12}{'hard resets (3 seeds)':<26}{'mean':>8}{'eval return':>14}{'idle':>8}"]
    for mode, runs in results.items():
        resets = [r.hard_resets for r in runs]
        lines.append(f"{mode:<12}{str(resets):<26}{np.mean(resets):>8.1f}"
                     f"{np.mean([r.eval_return for r in runs]):>14.1f}{runs[0].idle_return:>8.1f}")
    table = "\n".join(lines) + "\n"
    print(table, end="")
    (out / "table.txt").write_text(table)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return results
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for mode, color in (("lnt", "tab:blue"), ("status_quo", "tab:orange")):
        for i, r in enumerate(results[mode]):
            p = np.genfromtxt(r.folder / "progress.csv", delimiter=",", names=True)
            ax.plot(p["env_steps"], p["hard_resets"], color=color, label=mode if i == 0 else None)
    ax.set_xlabel("env steps")
    ax.set_ylabel("hard resets")
    ax.set_title("Python corridor: Leave No Trace against the status quo")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "hard_resets.png", dpi=100)
    print(f"figure: {out / 'hard_resets.png'}")
    return results


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1]).absolute(), int(sys.argv[2]) if len(sys.argv) > 2 else 4000)
