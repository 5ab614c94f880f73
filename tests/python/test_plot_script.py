"""scripts/lnt_plot.py on small synthetic run folders: paper_axes.png (deployed return against hard
resets, env steps and forward steps, with the idle line), calibration.png from phases.csv, the
comparison's paper_axes.png (the name every sweep's figure has), an experiment's paper_axes.png, and its one-line errors."""
import csv
import importlib.util
import json
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("matplotlib")  # the plot script's own requirement (Debian: python3-matplotlib)
SCRIPT = SOURCE_DIR / "scripts" / "lnt_plot.py"
PROGRESS = ["episode", "env_steps", "forward_steps", "episode_return", "hard_reset", "hard_resets",
            "irreversible_visits", "lifetime_reward_per_step", "eval_return"]
PHASES = ["phase", "episode", "kind", "start_step", "steps", "outcome", "attempt", "began_fallen", "fell",
          "q_first_mean", "q_first_min", "q_first_max", "q_veto_mean", "q_veto_min", "q_veto_max",
          "discounted_reset_return", "end_x"]
OUTCOMES = ["reached", "failed", "fell", "handed_back"]


def make_run(folder, episodes=40, evaluate_every=10, idle=True, env="cliff-cheetah", phases=True):
    """A run folder: progress.csv (forward steps 10 + episode % 5, a hard reset every third episode),
    summary.json and, if asked, a phases.csv with a forward and a reset row per episode."""
    folder.mkdir(parents=True)
    steps, resets, rows, phase_rows = 0, 0, [], []
    for ep in range(1, episodes + 1):
        forward, reset = 10 + ep % 5, 5 + ep % 3
        phase_rows.append([ep, "forward", steps, forward, "horizon", "", 0, 0, 0.5, "", "", "", "", "", "", 0.1])
        steps += forward
        outcome = OUTCOMES[ep % len(OUTCOMES)]
        phase_rows.append([ep, "reset", steps, reset, outcome, 1, ep % 2, int(outcome == "fell"), 1.0 + ep / episodes,
                           "", "", "", "", "", "" if ep == 3 else 0.5 + ep / episodes, 0.2])
        steps += reset
        resets += ep % 3 == 0
        evaluation = 5.0 + ep / 4 if ep % evaluate_every == 0 else ""
        rows.append([ep, steps, forward, forward * 0.1, int(ep % 3 == 0), resets, 0, 0.05, evaluation])
    write_csv(folder / "progress.csv", PROGRESS, rows)
    if phases:
        write_csv(folder / "phases.csv", PHASES, [[i] + row for i, row in enumerate(phase_rows, 1)])
    summary = {"run": folder.name, "env": env, "mode": "lnt", "horizon": 20, "counters": {"hard_resets": resets},
               "final_eval": {"success_rate": 0.5}}
    if idle:
        summary["idle_eval"] = {"episodes": 5, "mean_return": 4.0, "success_rate": 0.0}
    (folder / "summary.json").write_text(json.dumps(summary))
    return folder


def write_csv(path, header, rows):
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def plot(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))


def load_script():
    """The plot script as a module (its functions), without writing bytecode next to it."""
    spec = importlib.util.spec_from_file_location("lnt_plot", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    dont_write, sys.dont_write_bytecode = sys.dont_write_bytecode, True
    try:
        spec.loader.exec_module(module)
    finally:
        sys.dont_write_bytecode = dont_write
    return module


def test_a_run_with_evaluations_and_phases_gets_paper_axes_and_calibration(tmp_path):
    run = make_run(tmp_path / "syn-lnt-seed0")
    result = plot(run)
    assert result.returncode == 0, result.stderr
    for figure in ("training.png", "paper_axes.png", "calibration.png"):
        assert (run / "plots" / figure).stat().st_size > 0, result.stdout
        assert f"wrote {run / 'plots' / figure}" in result.stdout


def test_without_evaluations_or_phases_those_figures_are_left_out(tmp_path):
    run = make_run(tmp_path / "old", evaluate_every=1000, idle=False, phases=False)
    result = plot(run, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["training.png"]


def test_phases_without_a_reset_phase_with_values_write_no_calibration(tmp_path):
    run = make_run(tmp_path / "forward-only")
    rows = list(csv.reader((run / "phases.csv").open()))
    write_csv(run / "phases.csv", rows[0], [r for r in rows[1:] if r[2] == "forward"])
    result = plot(run)
    assert result.returncode == 0, result.stderr
    assert (run / "plots" / "paper_axes.png").exists() and not (run / "plots" / "calibration.png").exists()
    assert "no calibration.png" in result.stdout


@pytest.mark.parametrize("damage, message", [
    (lambda text: "", "the file is empty (no header line)"),
    (lambda text: text.replace(",outcome,", ",result,", 1), "missing column(s) outcome"),
    (lambda text: text + "99,40,reset,abc,3,reached,1,0,0,1,,,,,,1,0\n", "column start_step is not a number: 'abc'"),
    (lambda text: text + "99,40,reset,100,,reached,1,0,0,1,,,,,,1,0\n", "column steps is empty"),
    (lambda text: text + "99,40,reset,100\n", "4 fields, the header has 17"),
])
def test_a_damaged_phases_csv_is_one_error_line_and_status_2(tmp_path, damage, message):
    run = make_run(tmp_path / "damaged")
    (run / "phases.csv").write_text(damage((run / "phases.csv").read_text()))
    result = plot(run)
    assert result.returncode == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], result.stderr


def test_read_phases_keeps_the_reset_rows_and_leaves_empty_values_nan(tmp_path):
    lnt_plot = load_script()
    run = make_run(tmp_path / "r", episodes=8)
    phases = lnt_plot.read_phases(run / "phases.csv")
    assert len(phases["steps"]) == 8 and set(phases["outcome"]) <= set(OUTCOMES)
    assert list(phases["began_fallen"]) == [ep % 2 for ep in range(1, 9)]
    ret = phases["discounted_reset_return"]
    assert ret[2] != ret[2] and ret[0] == pytest.approx(0.625)  # episode 3's return is empty: NaN
    assert lnt_plot.calibrated(phases).sum() == 7


def test_paper_axes_x_values_and_the_idle_return(tmp_path):
    lnt_plot = load_script()
    run = lnt_plot.load_run(make_run(tmp_path / "r", episodes=20))
    returns, xs = lnt_plot.deployed_points(run["progress"])
    assert list(returns) == [7.5, 10.0]
    assert list(xs["hard_resets"]) == [3, 6]
    assert list(xs["forward_steps"]) == [sum(10 + e % 5 for e in range(1, n + 1)) for n in (10, 20)]
    assert list(xs["env_steps"]) == [sum(15 + e % 5 + e % 3 for e in range(1, n + 1)) for n in (10, 20)]
    assert lnt_plot.idle_return(run["summary"]) == 4.0 and lnt_plot.idle_return({"run": "old"}) is None


def test_a_comparison_gets_paper_axes(tmp_path):
    runs = [make_run(tmp_path / f"syn-lnt-seed{s}") for s in range(2)]
    runs += [make_run(tmp_path / "syn-hop-seed0", env="hopper", idle=False, phases=False)]
    result = plot(*runs, "--out", tmp_path / "out")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "out" / "paper_axes.png").exists()
    assert (tmp_path / "out" / "syn-lnt-seed1" / "calibration.png").exists()


def test_an_experiment_gets_paper_axes_with_a_panel_per_task(tmp_path):
    lnt_plot = load_script()
    cells = [{"cell": f"{env}-lnt", "env": env, "mode": "lnt", "runs": [f"{env}-lnt-seed0"]}
             for env in ("cliff-cheetah", "hopper")]
    runs_by_cell = {c["cell"]: [lnt_plot.load_run(make_run(tmp_path / c["runs"][0], env=c["env"]))] for c in cells}
    report = {"experiment": {"title": "two tasks", "seeds": 1, "total_steps": 600}, "cells": cells}
    lnt_plot.plot_experiment_paper_axes(report, runs_by_cell, lnt_plot.group_colours(runs_by_cell),
                                        tmp_path / "out" / "paper_axes.png")
    assert (tmp_path / "out" / "paper_axes.png").exists()
