#!/usr/bin/env python3
# lnt_plot.py: plots for lnt ("Leave No Trace") run folders.
#
# Reads each run folder's progress.csv and summary.json (and phases.csv, if there) and writes
#   RUN_DIR/plots/training.png        step reward, cumulative hard resets and irreversible visits
#   RUN_DIR/plots/paper_axes.png      deployed return against cumulative hard resets (the paper's
#                                     figure), env steps and forward steps, with the idle return
#                                     (if the run evaluated)
#   RUN_DIR/plots/aborts_heatmap.png  early aborts per grid cell (grid envs)
#   RUN_DIR/plots/abort_falls.png     after early aborts: steps to the fall, and the share that fell
#   RUN_DIR/plots/calibration.png     from phases.csv: the reset critics' value against the discounted
#                                     reset return each reset phase earned, and the share of reset
#                                     phases that reached the reset set over env steps
# and, given several run folders, comparison plots in OUT_DIR (a plain `lnt sweep` writes these; the
# names are those of an experiment's figures where the figure is the same kind):
#   curves.png       the training panels, one mean curve and band per config group
#   metrics.png      final hard resets and deployed success rate, a bar per config group
#   paper_axes.png   deployed return against cumulative hard resets per config group, a panel per task
#   episodes.png     steps and reward per episode and per life
#   abort_falls.png  steps from an early abort to the fall, and the share that fell, per config
#                    group (if any run aborted);
# and, given an experiment's results (`lnt sweep`'s experiment.json), its figures in OUT_DIR:
#   metrics.png     each metric against the grid value: mean, 95% CI error bars and every seed
#   curves.png      learning curves per cell (config x grid value) against env steps
#   paper_axes.png  deployed return against cumulative hard resets per cell, a panel per task
#   trade_off.png   one metric against another per cell (the experiment's trade_off)
#
# Usage: python3 lnt_plot.py RUN_DIR [RUN_DIR ...] [--out OUT_DIR]
#        python3 lnt_plot.py --experiment EXPERIMENT_JSON --out OUT_DIR
# Needs python3 with numpy and matplotlib (Debian: python3-matplotlib).
# Errors print one "error: ..." line and exit with status 2.

import argparse
import csv
import json
import re
import sys
import warnings
from pathlib import Path

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle
except ImportError as exc:
    print(f"error: {exc.name} is needed to plot (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(2)

# The files of a run folder this script reads, as lnt::RunFolder names them (include/lnt/run/folders.hpp).
PROGRESS_FILE, SUMMARY_FILE, PHASES_FILE = "progress.csv", "summary.json", "phases.csv"

# progress.csv columns this script reads (by name; others are ignored).
PROGRESS_COLUMNS = ("episode", "env_steps", "forward_steps", "episode_return", "hard_reset", "hard_resets",
                    "irreversible_visits", "lifetime_reward_per_step", "eval_return")
MAY_BE_EMPTY = ("eval_return", "abort_to_fall_steps")  # empty except on rows with an evaluation, a post-abort fall
# columns read when there (runs written before them lack them: None then)
OPTIONAL_COLUMNS = ("early_abort", "abort_to_fall_steps", "aborts_by_failure_critic")
STATUS_QUO_LABEL = "status quo\n(one hard reset per episode)"
SMOOTHING_FRACTION = 0.05  # moving-average window, as a fraction of the episodes
COMPARE_POINTS = 200  # points of the common env-step grid in comparisons
ABSORBING = ("H", "A")
IDLE_LABEL = "idle (zero action)"
# paper_axes.png's panels: the x column (at the evaluation rows), its axis label and the panel's title
PAPER_AXES = (("hard_resets", "cumulative hard resets", "(a) against cumulative hard resets (the paper's figure)"),
              ("env_steps", "environment steps", "(b) against environment steps"),
              ("forward_steps", "forward steps (cumulative)", "(c) against forward steps"))
SEED_CURVES = ("thin lines: single seeds; thick line and dots: the mean over seeds at each evaluation (x and y)\n"
               f"dashed grey: {IDLE_LABEL}, mean over the seeds that have it")
# phases.csv columns this script reads (of the reset rows only)
PHASE_COLUMNS = ("kind", "start_step", "steps", "outcome", "began_fallen", "q_first_mean", "discounted_reset_return")
PHASE_NUMBERS = PHASE_COLUMNS[1:3] + PHASE_COLUMNS[4:]  # parsed as numbers; the last two may be empty
OUTCOME_COLOURS = {"reached": "C2", "failed": "C1", "fell": "C3", "terminated": "C4", "handed_back": "C0",
                   "simulation_failure": "black"}  # a reset phase's outcome; others grey
REACH_BINS = 12  # env-step bins of calibration.png's share of reset phases that reached the reset set


class PlotError(Exception):
    """A problem with the input that ends the script with status 2."""


# ----------------------------------------------------------------------------- reading


def read_progress(path):
    """Read progress.csv into a dict of column name -> float array (NaN where empty)."""
    if not path.is_file():
        raise PlotError(f"{path}: no such file")
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        if not reader.fieldnames:
            raise PlotError(f"{path}: the file is empty (no header line)")
        missing = [c for c in PROGRESS_COLUMNS if c not in reader.fieldnames]
        if missing:
            raise PlotError(f"{path}: missing column(s) {', '.join(missing)}")
        columns = PROGRESS_COLUMNS + tuple(c for c in OPTIONAL_COLUMNS if c in reader.fieldnames)
        rows = [[parse_number(row.get(c), path, reader.line_num, c) for c in columns] for row in reader]
    table = np.array(rows, dtype=float).reshape(len(rows), len(columns))
    progress = {c: table[:, i] for i, c in enumerate(columns)}
    for c in OPTIONAL_COLUMNS:
        progress.setdefault(c, None)
    return progress


def parse_number(text, path, line, column):
    """Parse one CSV field; an empty optional field is NaN ("not measured")."""
    text = (text or "").strip()
    if not text:
        if column in MAY_BE_EMPTY:
            return float("nan")
        raise PlotError(f"{path}: line {line}: column {column} is empty")
    try:
        return float(text)
    except ValueError:
        raise PlotError(f"{path}: line {line}: column {column} is not a number: {text!r}") from None


def read_json(path):
    """Parse a JSON file; a missing or malformed one is a PlotError naming it."""
    if not path.is_file():
        raise PlotError(f"{path}: no such file")
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise PlotError(f"{path}: malformed JSON ({exc})") from None


def read_summary(path):
    """Read and check summary.json."""
    summary = read_json(path)
    problem = summary_problem(summary)
    if problem:
        raise PlotError(f"{path}: malformed summary: {problem}")
    return summary


def summary_problem(s):
    """Describe what is wrong with a parsed summary, or return None."""
    if not isinstance(s, dict):
        return "not a JSON object"
    for key in ("run", "env", "mode", "horizon", "counters", "final_eval"):
        if key not in s:
            return f'no "{key}"'
    if not is_number(s["horizon"]) or s["horizon"] <= 0:
        return '"horizon" is not a positive number'
    if not isinstance(s["counters"], dict) or not is_number(s["counters"].get("hard_resets")):
        return 'no number "counters.hard_resets"'
    if not isinstance(s["final_eval"], dict) or not is_number(s["final_eval"].get("success_rate")):
        return 'no number "final_eval.success_rate"'
    return grid_problem(s["grid"]) if "grid" in s else None


def grid_problem(g):
    """Describe what is wrong with a summary's "grid" object, or return None."""
    if not isinstance(g, dict):
        return '"grid" is not an object'
    rows, cols, cells, aborts = (g.get(k) for k in ("rows", "cols", "cells", "aborts_by_cell"))
    if not (isinstance(rows, int) and isinstance(cols, int) and rows > 0 and cols > 0):
        return '"grid.rows"/"grid.cols" are not positive integers'
    if not (isinstance(cells, list) and len(cells) == rows and all(isinstance(r, str) and len(r) == cols for r in cells)):
        return f'"grid.cells" is not {rows} strings of {cols} letters'
    if not (isinstance(aborts, list) and len(aborts) == rows * cols and all(is_number(a) for a in aborts)):
        return f'"grid.aborts_by_cell" is not {rows * cols} numbers'
    if not (is_number(g.get("fraction_aborts_next_to_absorbing")) and is_number(g.get("aborts_in_absorbing"))):
        return 'no numbers "grid.fraction_aborts_next_to_absorbing" and "grid.aborts_in_absorbing"'
    return None


def is_number(x):
    """True for a JSON number (not a bool)."""
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def load_run(run_dir):
    """Load one run folder into a dict: name, group, dir, progress, summary."""
    folder = Path(run_dir)
    if not folder.is_dir():
        raise PlotError(f"{folder}: no such run folder")
    name = folder.resolve().name
    return {
        "name": name,
        "group": config_group(name),
        "dir": folder,
        "progress": read_progress(folder / PROGRESS_FILE),
        "summary": read_summary(folder / SUMMARY_FILE),
    }


def config_group(run_name):
    """The run's config group: its folder name without a trailing -seed<N>."""
    return re.sub(r"-seed\d+$", "", run_name)


def read_phases(path):
    """Read the reset rows of phases.csv (forward rows are skipped unparsed) into a dict of column ->
    array: start_step, steps, began_fallen, q_first_mean, discounted_reset_return (NaN where empty)
    as floats, outcome as strings."""
    with path.open(newline="") as f:
        reader = csv.reader(f)
        header = next(reader, None)
        if not header:
            raise PlotError(f"{path}: the file is empty (no header line)")
        missing = [c for c in PHASE_COLUMNS if c not in header]
        if missing:
            raise PlotError(f"{path}: missing column(s) {', '.join(missing)}")
        kind, start, steps, outcome, fallen, q, ret = (header.index(c) for c in PHASE_COLUMNS)
        width = max(kind, start, steps, outcome, fallen, q, ret) + 1
        numbers, outcomes = [], []
        nan = float("nan")
        for fields in reader:
            if len(fields) < width:
                if not fields:
                    continue  # a blank line
                raise PlotError(f"{path}: line {reader.line_num}: {len(fields)} fields, the header has {len(header)}")
            if fields[kind] != "reset":
                continue
            try:
                numbers.append((float(fields[start]), float(fields[steps]), float(fields[fallen]),
                                float(fields[q]) if fields[q] else nan, float(fields[ret]) if fields[ret] else nan))
            except ValueError:
                raise phase_error(path, reader.line_num, header, fields) from None
            outcomes.append(fields[outcome])
    table = np.array(numbers, dtype=float).reshape(len(numbers), len(PHASE_NUMBERS))
    phases = {c: table[:, i] for i, c in enumerate(PHASE_NUMBERS)}
    phases["outcome"] = np.array(outcomes, dtype=object)
    return phases


def phase_error(path, line, header, fields):
    """The PlotError of a phases.csv row with a field that is not a number (or empty where it may not be)."""
    for column in PHASE_NUMBERS:
        text = fields[header.index(column)]
        if not text and column in PHASE_NUMBERS[:3]:
            return PlotError(f"{path}: line {line}: column {column} is empty")
        try:
            float(text or "nan")
        except ValueError:
            return PlotError(f"{path}: line {line}: column {column} is not a number: {text!r}")
    return PlotError(f"{path}: line {line}: malformed row")


# ----------------------------------------------------------------------------- series


def step_reward(progress):
    """Smoothed forward reward per step vs env steps, and the window (episodes)."""
    keep = progress["forward_steps"] > 0
    x = progress["env_steps"][keep]
    y = progress["episode_return"][keep] / progress["forward_steps"][keep]
    window = max(1, round(SMOOTHING_FRACTION * len(y)))
    return x, moving_average(y, window), window


def moving_average(y, window):
    """Trailing moving average; the first points average what there is so far."""
    sums = np.cumsum(np.insert(y, 0, 0.0))
    ends = np.arange(1, len(y) + 1)
    starts = np.maximum(ends - window, 0)
    return (sums[ends] - sums[starts]) / (ends - starts)


def eval_per_step(progress, horizon):
    """Deployed evaluation return per step (eval_return / horizon) where evaluated."""
    keep = np.isfinite(progress["eval_return"])
    return progress["env_steps"][keep], progress["eval_return"][keep] / horizon


def deployed_points(progress):
    """The deployed return at each evaluation row, and the x values of paper_axes.png there:
    {column: array} for cumulative hard resets, env steps and forward steps (summed over the episodes)."""
    keep = np.isfinite(progress["eval_return"])
    xs = {"hard_resets": progress["hard_resets"], "env_steps": progress["env_steps"],
          "forward_steps": np.cumsum(progress["forward_steps"])}
    return progress["eval_return"][keep], {c: x[keep] for c, x in xs.items()}


def has_evaluations(run):
    """True when the run has a deployed evaluation (an eval_return) on some row."""
    return bool(np.isfinite(run["progress"]["eval_return"]).any())


def idle_return(summary):
    """The task's idle return (summary.json's idle_eval.mean_return); None when absent, as in older summaries."""
    idle = summary.get("idle_eval")
    value = idle.get("mean_return") if isinstance(idle, dict) else None
    return float(value) if is_number(value) else None


def task_of(runs):
    """The one task (summary env) of runs; None when they are on several."""
    envs = {str(r["summary"]["env"]) for r in runs}
    return envs.pop() if len(envs) == 1 else None


def shared_idle(runs):
    """The mean idle return of runs on one task over those that have one (it differs a little by seed:
    other evaluation episodes); None when they are on several tasks or none has one."""
    values = [v for v in (idle_return(r["summary"]) for r in runs) if v is not None]
    if not values or task_of(runs) is None:
        return None
    return float(np.mean(values))


def cumulative(progress, column):
    """A cumulative count column (hard_resets, irreversible_visits) vs env steps, starting from (0, 0)."""
    return np.insert(progress["env_steps"], 0, 0.0), np.insert(progress[column], 0, 0.0)


def on_grid(grid, x, y, extrapolate=True):
    """Linear interpolation of (x, y) onto grid; NaN outside x's range unless extrapolate."""
    if len(x) == 0:
        return np.full(len(grid), np.nan)
    values = np.interp(grid, x, y)
    if not extrapolate:
        values[(grid < x[0]) | (grid > x[-1])] = np.nan
    return values


BOOTSTRAP_RESAMPLES = 2000  # as lnt's tables (core/statistics.hpp)


def band(stack):
    """Mean over runs (rows) of a stack, ignoring NaN, and the 95% percentile
    interval of that mean over seeded bootstrap resamples of the runs: the
    same figure for the same runs, run after run. One run: the band is the curve."""
    stack = np.asarray(stack, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns stay NaN
        mean = np.nanmean(stack, axis=0)
        if len(stack) < 2:
            return mean, mean, mean
        rng = np.random.default_rng(0)
        rows = rng.integers(0, len(stack), size=(BOOTSTRAP_RESAMPLES, len(stack)))
        means = np.nanmean(stack[rows], axis=1)
        return mean, np.nanpercentile(means, 2.5, axis=0), np.nanpercentile(means, 97.5, axis=0)


def interval_of(m):
    """A metric entry's 95% interval of the mean (lnt's bootstrap); mean +- sd for an older experiment.json."""
    ci = m.get("mean_ci")
    if ci:
        return ci["low"], ci["high"]
    return m["mean"] - m["sd"], m["mean"] + m["sd"]


def error_of(m):
    """Asymmetric error bar ([below], [above]) of a metric entry's interval around its mean."""
    low, high = interval_of(m)
    return [[max(m["mean"] - low, 0.0)], [max(high - m["mean"], 0.0)]]


CI_LABEL = "95% bootstrap CI of the mean over seeds"


# ----------------------------------------------------------------------------- drawing


def group_colours(names):
    """One matplotlib colour per group name, in the order given: the default
    cycle for up to ten, tab20's twenty colours beyond (then they repeat)."""
    names = list(names)
    if len(names) <= 10:
        return {name: f"C{i}" for i, name in enumerate(names)}
    palette = plt.get_cmap("tab20")
    return {name: palette(i % 20) for i, name in enumerate(names)}


def draw_status_quo(ax, last_step, horizon, label=STATUS_QUO_LABEL):
    """Dashed grey line: hard resets of a status-quo agent, env_steps / horizon."""
    steps = np.array([0.0, last_step])
    ax.plot(steps, steps / horizon, "--", color="grey", linewidth=1.2, label=label, zorder=3)


def draw_idle(ax, value, label=IDLE_LABEL):
    """Dashed grey line at the idle return (the zero action's deployed return); nothing if None."""
    if value is not None:
        ax.axhline(value, color="grey", linestyle="--", linewidth=1.2, label=label, zorder=2)


def draw_band(ax, grid, curves, colour, label):
    """Mean of curves (one per seed) with a shaded band: the 95% bootstrap CI of the mean."""
    mean, low, high = band(curves)
    ax.fill_between(grid, low, high, color=colour, alpha=0.2, linewidth=0)
    ax.plot(grid, mean, color=colour, linewidth=1.8, label=label)


def style_panels(reward_ax, resets_ax, falls_ax):
    """Axis labels, grids and outside-right legends of the three training panels."""
    reward_ax.set_ylabel("average step reward")
    resets_ax.set_ylabel("cumulative hard resets")
    falls_ax.set_ylabel("cumulative visits")
    falls_ax.set_xlabel("environment steps")
    for ax in (resets_ax, falls_ax):
        ax.set_ylim(bottom=0)
    falls_ax.set_xlim(left=0)
    for ax in (reward_ax, resets_ax, falls_ax):
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)


def training_figure():
    """A figure with the three training panels sharing the env-step axis."""
    fig, (reward_ax, resets_ax, falls_ax) = plt.subplots(3, 1, sharex=True, figsize=(11, 9.5), layout="constrained")
    reward_ax.set_title("(a) average step reward", loc="left", fontsize="medium")
    resets_ax.set_title("(b) cumulative hard resets", loc="left", fontsize="medium")
    falls_ax.set_title("(c) cumulative visits of irreversible states (falls, holes, pits)", loc="left",
                       fontsize="medium")
    return fig, reward_ax, resets_ax, falls_ax


def save(fig, path):
    """Write a figure as PNG, close it and report the path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


# ----------------------------------------------------------------------------- single-run plots


def plot_training(run, path):
    """training.png: step reward (with deployed evaluations), hard resets and irreversible visits of one run."""
    progress, summary = run["progress"], run["summary"]
    fig, reward_ax, resets_ax, falls_ax = training_figure()
    x, y, window = step_reward(progress)
    reward_ax.plot(x, y, color="C0", linewidth=1.5, label=f"forward episodes\n(return / steps, moving\naverage of {window})")
    eval_x, eval_y = eval_per_step(progress, summary["horizon"])
    if len(eval_x):
        reward_ax.plot(eval_x, eval_y, "o", color="C3", markersize=5, label="deployed evaluation\n(return / horizon)")
    steps, resets = cumulative(progress, "hard_resets")
    resets_ax.plot(steps, resets, color="C0", linewidth=1.8, label=f"this run ({summary['mode']})")
    draw_status_quo(resets_ax, steps[-1], summary["horizon"])
    falls_ax.plot(*cumulative(progress, "irreversible_visits"), color="C0", linewidth=1.8, label=f"this run ({summary['mode']})")
    style_panels(reward_ax, resets_ax, falls_ax)
    fig.suptitle(f"{summary['run']}  (mode {summary['mode']}, env {summary['env']})")
    save(fig, path)


def plot_paper_axes(run, path):
    """paper_axes.png: the deployed return against cumulative hard resets (the paper's figure), env steps
    and forward steps, with the task's idle return."""
    summary = run["summary"]
    returns, xs = deployed_points(run["progress"])
    idle = idle_return(summary)
    fig, axes = plt.subplots(1, 3, sharey=True, figsize=(15, 4.8), layout="constrained")
    for ax, (column, xlabel, title) in zip(axes, PAPER_AXES):
        ax.plot(xs[column], returns, "-o", color="C3", markersize=5, linewidth=1.4,
                label=f"deployed evaluation ({len(returns)})")
        draw_idle(ax, idle)
        ax.set_title(title, loc="left", fontsize="medium")
        ax.set_xlabel(xlabel)
        ax.set_xlim(left=0)
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("deployed return per episode")
    axes[0].legend(fontsize="small", frameon=False)
    fig.suptitle(f"{summary['run']}: deployed return  (mode {summary['mode']}, env {summary['env']})")
    save(fig, path)


def calibrated(phases):
    """The reset phases of calibration.png's scatter: with a step, the critics' value and the return."""
    return (phases["steps"] > 0) & np.isfinite(phases["q_first_mean"]) & np.isfinite(phases["discounted_reset_return"])


def draw_calibration(ax, phases):
    """The reset critics' value against the discounted reset return, a colour per outcome, the y = x line
    and the mean bias (all phases; those that reached) in the title."""
    keep = calibrated(phases)
    q, ret, outcome = phases["q_first_mean"][keep], phases["discounted_reset_return"][keep], phases["outcome"][keep]
    names, counts = np.unique(outcome, return_counts=True)
    size, alpha = (24, 0.7) if len(q) < 2000 else (9, 0.45)  # fewer phases, bigger dots
    for i in np.argsort(-counts, kind="stable"):  # the most common first: the rare ones stay visible on top
        mine = outcome == names[i]
        ax.scatter(q[mine], ret[mine], s=size, alpha=alpha, linewidths=0, color=OUTCOME_COLOURS.get(names[i], "grey"),
                   label=f"{names[i]} ({counts[i]})", rasterized=True)
    low, high = min(q.min(), ret.min()), max(q.max(), ret.max())
    ax.plot([low, high], [low, high], "--", color="black", linewidth=1.1, label="y = x (no bias)")
    bias = q - ret
    reached = outcome == "reached"
    parts = [f"{bias.mean():+.3g} over all {len(bias)}"]
    if reached.any():
        parts.append(f"{bias[reached].mean():+.3g} over the {int(reached.sum())} that reached")
    ax.set_title("(a) reset critics' value at a reset phase's first step against its discounted return\n"
                 f"mean bias (predicted - earned): {'; '.join(parts)}", loc="left", fontsize="medium")
    ax.set_xlabel("predicted: q_first_mean (mean of the reset critics)")
    ax.set_ylabel("earned: discounted_reset_return")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False, markerscale=2.5,
              title="outcome (phases)", title_fontsize="small")
    ax.grid(True, alpha=0.3)


def draw_reach_share(ax, phases):
    """The share of reset phases (with a step) that reached the reset set, per bin of env steps, one line
    for those that began upright and one for those that began fallen; marker area and text: phases per bin."""
    stepped = phases["steps"] > 0
    starts = phases["start_step"][stepped]
    reached = (phases["outcome"][stepped] == "reached").astype(float)
    fallen = phases["began_fallen"][stepped]
    edges = np.linspace(0.0, starts.max() + 1.0, REACH_BINS + 1)
    which = np.clip(np.searchsorted(edges, starts, side="right") - 1, 0, REACH_BINS - 1)
    centres = (edges[:-1] + edges[1:]) / 2
    lines = ((0, "began_fallen = 0 (began upright)", "C0", 7), (1, "began_fallen = 1 (began fallen)", "C3", -13))
    counts = {flag: np.bincount(which[fallen == flag], minlength=REACH_BINS) for flag, _, _, _ in lines}
    biggest = max(max(c.max() for c in counts.values()), 1)
    for flag, label, colour, offset in lines:
        n = counts[flag]
        if not n.sum():
            continue
        hits = np.bincount(which[fallen == flag], weights=reached[fallen == flag], minlength=REACH_BINS)
        has = n > 0
        share = hits[has] / n[has]
        ax.plot(centres[has], share, "-", color=colour, linewidth=1.4,
                label=f"{label}: {n.sum()} phases, {hits.sum() / n.sum():.0%} reached")
        ax.scatter(centres[has], share, s=12 + 160 * n[has] / biggest, color=colour, alpha=0.8, zorder=3)
        for x, y, k in zip(centres[has], share, n[has]):
            ax.annotate(f"{k}", (x, y), textcoords="offset points", xytext=(0, offset), ha="center", fontsize=7,
                        color=colour)
    ax.set_title(f"(b) share of reset phases that reached the reset set, in {REACH_BINS} bins of env steps\n"
                 "(marker area and the number by it: reset phases in the bin)", loc="left", fontsize="medium")
    ax.set_xlabel("environment steps at the phase's start")
    ax.set_ylabel("share that reached the reset set")
    ax.set_ylim(-0.12, 1.12)
    ax.set_xlim(0, edges[-1])
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.16), fontsize="small", frameon=False)
    ax.grid(True, alpha=0.3)


def plot_calibration(run, phases, path):
    """calibration.png: are the reset critics calibrated (their value against the return the phase
    earned), and how often do the reset phases reach the reset set over training?"""
    fig, (value_ax, share_ax) = plt.subplots(1, 2, figsize=(15, 6), layout="constrained",
                                             gridspec_kw={"width_ratios": (1.15, 1)})
    draw_calibration(value_ax, phases)
    draw_reach_share(share_ax, phases)
    fig.supxlabel("(a): the return is exact for a phase that reached the reset set; a phase that failed or fell was "
                  "cut at T steps, one handed back when the forward agent took over: its return is truncated",
                  fontsize="small", color="dimgrey")
    s = run["summary"]
    fig.suptitle(f"{s['run']}: reset phases (phases.csv; mode {s['mode']}, env {s['env']})")
    save(fig, path)


def label_cell(ax, image, r, c, letter, count):
    """Write a heat-map cell's map letter ('start' for S) and abort count, readable on its colour."""
    red, green, blue, _ = image.cmap(image.norm(count))
    colour = "black" if 0.299 * red + 0.587 * green + 0.114 * blue > 0.5 else "white"
    text = f"{letter}\nstart\n{count:g}" if letter == "S" else f"{letter}\n{count:g}"
    ax.text(c, r, text, ha="center", va="center", color=colour, fontsize=10, fontweight="bold")
    if letter in ABSORBING:
        ax.add_patch(Rectangle((c - 0.5, r - 0.5), 1, 1, fill=False, edgecolor="red", linewidth=3, clip_on=False))


def plot_aborts_heatmap(run, path):
    """aborts_heatmap.png: early aborts per grid cell, absorbing cells outlined in red."""
    summary, grid = run["summary"], run["summary"]["grid"]
    rows, cols = grid["rows"], grid["cols"]
    counts = np.array(grid["aborts_by_cell"], dtype=float).reshape(rows, cols)
    fig, ax = plt.subplots(figsize=(1.0 * cols + 2.6, 1.0 * rows + 1.6), layout="constrained")
    image = ax.imshow(counts, cmap="viridis", vmin=0)
    fig.colorbar(image, ax=ax, label="early aborts", shrink=0.9)
    for r in range(rows):
        for c in range(cols):
            label_cell(ax, image, r, c, grid["cells"][r][c], counts[r, c])
    ax.set_xticks(range(cols))
    ax.set_yticks(range(rows))
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    near = float(grid["fraction_aborts_next_to_absorbing"])
    inside = grid["aborts_in_absorbing"] / max(counts.sum(), 1.0)
    ax.set_title(f"{summary['run']}: early aborts by cell\n{near:.0%} next to an absorbing cell, "
                 f"{inside:.0%} inside one (too late)\n(absorbing cells H, A outlined in red)", fontsize="medium")
    save(fig, path)


def post_abort_phases(progress):
    """Env steps, steps-to-fall (NaN: no fall), fell (0/1) and by_failure (the failure critic vetoed, alone or
    with a reset critic) of each early-aborted episode."""
    aborted = progress["early_abort"] == 1
    delays = progress["abort_to_fall_steps"][aborted]
    by_failure = np.zeros(len(delays), dtype=bool)
    counted = progress["aborts_by_failure_critic"]
    if counted is not None:  # a cumulative count: it grows on the episodes the failure critic aborted
        by_failure = (np.diff(counted, prepend=0.0) > 0)[aborted]
    return progress["env_steps"][aborted], delays, np.isfinite(delays).astype(float), by_failure


# The two critics that may veto, with how their aborts are drawn: (by_failure, name, line style, colour in a single run)
VETOERS = ((True, "failure critic", "-", "C3"), (False, "reset critics alone", ":", "C0"))


def share_summary(fell, by_failure):
    """'k of n fell (p%)' for each critic that aborted, joined by '; '."""
    parts = []
    for flag, name, _, _ in VETOERS:
        f = fell[by_failure == flag]
        if len(f):
            parts.append(f"after {name}: {int(f.sum())} of {len(f)} fell ({f.mean():.0%})")
    return "; ".join(parts)


def has_abort_falls(run):
    """True when the run recorded abort-to-fall steps and made an early abort."""
    progress = run["progress"]
    return progress["abort_to_fall_steps"] is not None and bool((progress["early_abort"] == 1).any())


def abort_falls_figure():
    """A figure with the two abort-to-fall panels."""
    fig, (delay_ax, share_ax) = plt.subplots(1, 2, figsize=(13, 4.8), layout="constrained")
    delay_ax.set_title("(a) steps from an early abort to the fall of its reset phase", loc="left", fontsize="medium")
    delay_ax.set_xlabel("reset steps after the abort")
    delay_ax.set_ylabel("post-abort reset phases")
    share_ax.set_title("(b) share of post-abort reset phases that fall", loc="left", fontsize="medium")
    share_ax.set_xlabel("environment steps")
    share_ax.set_ylabel("share ending in a fall")
    share_ax.set_ylim(-0.02, 1.02)
    for ax in (delay_ax, share_ax):
        ax.grid(True, alpha=0.3)
    return fig, delay_ax, share_ax


def delay_bins(delays):
    """Integer-centred histogram bins up to the longest delay."""
    top = int(np.nanmax(delays)) if np.isfinite(delays).any() else 1
    width = max(1, int(np.ceil(top / 60)))
    return np.arange(0.5, top + width + 0.5, width)


def draw_share(ax, steps, fell, colour, label, style="-"):
    """Moving share of post-abort phases that fell, against env steps."""
    window = max(1, round(SMOOTHING_FRACTION * len(fell)))
    ax.plot(steps, moving_average(fell, window), color=colour, linewidth=1.6, linestyle=style,
            label=f"{label}\n(moving average of {window} aborts)" if label else None)


def plot_abort_falls(run, path):
    """abort_falls.png: how early the aborts come: steps to the fall, and the share of aborts followed by one."""
    steps, delays, fell, by_failure = post_abort_phases(run["progress"])
    fig, delay_ax, share_ax = abort_falls_figure()
    falls = delays[np.isfinite(delays)]
    if len(falls):
        bins = delay_bins(falls)
        for flag, name, _, colour in VETOERS:
            mine = delays[np.isfinite(delays) & (by_failure == flag)]
            if len(mine):
                delay_ax.hist(mine, bins=bins, color=colour, alpha=0.6, label=f"after {name}: {len(mine)} falls")
        delay_ax.axvline(np.median(falls), color="black", linestyle="--", linewidth=1.2,
                         label=f"median {np.median(falls):g} steps")
        delay_ax.legend(fontsize="small", frameon=False)
    else:
        delay_ax.text(0.5, 0.5, "no post-abort fall", ha="center", va="center", transform=delay_ax.transAxes)
    for flag, name, _, colour in VETOERS:
        mine = by_failure == flag
        if mine.any():
            draw_share(share_ax, steps[mine], fell[mine], colour, f"aborts by the {name}")
    share_ax.legend(fontsize="small", frameon=False)
    s = run["summary"]
    split = share_summary(fell, by_failure)
    fig.suptitle(f"{s['run']}: post-abort reset phases {split}")
    save(fig, path)
    print(f"  post-abort reset phases {split}")


def write_run_plots(run, plots=None):
    """All single-run plots of one run into `plots` (default: RUN_DIR/plots/)."""
    plots = plots or run["dir"] / "plots"
    plot_training(run, plots / "training.png")
    if has_evaluations(run):
        plot_paper_axes(run, plots / "paper_axes.png")
    grid = run["summary"].get("grid")
    if grid and sum(grid["aborts_by_cell"]) > 0:
        plot_aborts_heatmap(run, plots / "aborts_heatmap.png")
    if has_abort_falls(run):
        plot_abort_falls(run, plots / "abort_falls.png")
    if (run["dir"] / PHASES_FILE).is_file():
        phases = read_phases(run["dir"] / PHASES_FILE)
        if calibrated(phases).any():
            plot_calibration(run, phases, plots / "calibration.png")
        else:
            print(f"  {run['dir'] / 'phases.csv'}: no reset phase with a step, a critics' value and a return; "
                  "no calibration.png")


# ----------------------------------------------------------------------------- comparison plots


def group_runs(runs):
    """Runs by config group, groups in the order first seen."""
    groups = {}
    for run in runs:
        groups.setdefault(run["group"], []).append(run)
    return groups


def group_label(name, members):
    """Legend label of a group: its name and number of seeds."""
    return f"{name} ({len(members)} seed{'' if len(members) == 1 else 's'})"


def draw_group_training(reward_ax, resets_ax, falls_ax, steps, members, colour, label):
    """One group's mean curves and bands in the three training panels."""
    rewards = [on_grid(steps, *step_reward(r["progress"])[:2]) for r in members]
    draw_band(reward_ax, steps, rewards, colour, label)
    evals = [on_grid(steps, *eval_per_step(r["progress"], r["summary"]["horizon"]), extrapolate=False) for r in members]
    eval_mean = band(evals)[0]
    if np.isfinite(eval_mean).any():
        reward_ax.plot(steps, eval_mean, "--", color=colour, linewidth=1.2)
    for ax, column in ((resets_ax, "hard_resets"), (falls_ax, "irreversible_visits")):
        draw_band(ax, steps, [on_grid(steps, *cumulative(r["progress"], column)) for r in members], colour, label)


def plot_compare_training(groups, colours, path):
    """curves.png (a comparison's): the training panels with one mean curve and band per group."""
    runs = [r for members in groups.values() for r in members]
    steps = np.linspace(0, min(r["progress"]["env_steps"][-1] for r in runs), COMPARE_POINTS)  # common grid
    fig, reward_ax, resets_ax, falls_ax = training_figure()
    for name, members in groups.items():
        draw_group_training(reward_ax, resets_ax, falls_ax, steps, members, colours[name], group_label(name, members))
    key = [Line2D([], [], color="grey", label="forward episodes (moving avg.)"),
           Line2D([], [], color="grey", linestyle="--", label="deployed evaluation\n(return / horizon)"),
           Rectangle((0, 0), 1, 1, color="grey", alpha=0.3, label=CI_LABEL)]
    horizons = sorted({r["summary"]["horizon"] for r in runs})
    for horizon in horizons:
        suffix = f"\n(horizon {horizon:g})" if len(horizons) > 1 else ""
        draw_status_quo(resets_ax, steps[-1], horizon, STATUS_QUO_LABEL + suffix)
    style_panels(reward_ax, resets_ax, falls_ax)
    handles, _ = reward_ax.get_legend_handles_labels()
    reward_ax.legend(handles=handles + key, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    fig.suptitle(f"comparison over seeds: mean (line) and 95% bootstrap CI of the mean (band), first {steps[-1]:g} env steps")
    save(fig, path)


def draw_return_vs_resets(ax, members, colour, label):
    """Deployed return against cumulative hard resets: each seed thin, and the group's mean (hard resets
    and return) at each evaluation thick, up to the fewest evaluations of a seed. False if none evaluated."""
    curves = [(xs["hard_resets"], returns) for returns, xs in (deployed_points(r["progress"]) for r in members)
              if len(returns)]
    if not curves:
        return False
    for x, y in curves:
        ax.plot(x, y, "-", color=colour, linewidth=0.8, alpha=0.35)
    count = min(len(y) for _, y in curves)
    mean_x = np.mean([x[:count] for x, _ in curves], axis=0)
    mean_y = np.mean([y[:count] for _, y in curves], axis=0)
    ax.plot(mean_x, mean_y, "-o", color=colour, linewidth=1.8, markersize=4, label=label)
    return True


def plot_paper_panels(panels, path, title):
    """A panel per task of deployed return against cumulative hard resets: panels are
    (task or None, [(label, runs, colour)]); the idle line where the task is known. The title's lines are
    wrapped to the figure's width."""
    cols = min(3, len(panels))
    rows = (len(panels) + cols - 1) // cols
    width = max(10.0, 5.2 * cols)
    fig, axes = plt.subplots(rows, cols, figsize=(width, 4.2 * rows + 1.4), layout="constrained", squeeze=False)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax, (task, curves) in zip(axes.flat, panels):
        drawn = [draw_return_vs_resets(ax, members, colour, label) for label, members, colour in curves]
        if task is not None:
            draw_idle(ax, shared_idle([r for (_, members, _), ok in zip(curves, drawn) if ok for r in members]))
        ax.set_title(task if task is not None else "runs on several tasks", fontsize="medium")
        ax.set_xlabel("cumulative hard resets")
        ax.set_ylabel("deployed return per episode")
        ax.set_xlim(left=0)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", frameon=False)
    fig.suptitle("\n".join(part for line in title.split("\n") for part in wrap(line, int(width * 10.5))))
    save(fig, path)


def plot_compare_paper_axes(groups, colours, path):
    """paper_axes.png (a comparison's): deployed return against cumulative hard resets per config group (the
    paper's figure), a panel per task, with the task's idle return."""
    evaluated = {name: members for name, members in groups.items() if any(has_evaluations(r) for r in members)}
    if not evaluated:
        return
    tasks = {}
    for name, members in evaluated.items():
        tasks.setdefault(task_of(members), []).append((group_label(name, members), members, colours[name]))
    plot_paper_panels(list(tasks.items()), path, f"deployed return against cumulative hard resets per config group\n"
                      f"{SEED_CURVES}")


def draw_group_bars(ax, groups, colours, value):
    """Bars of the mean of value(summary) per group with its 95% bootstrap CI, each seed's value as a dot."""
    for i, (name, members) in enumerate(groups.items()):
        values = np.array([value(r["summary"]) for r in members], dtype=float)
        ax.bar(i, values.mean(), width=0.6, color=colours[name], alpha=0.55, edgecolor=colours[name])
        mean, low, high = (v[0] for v in band(values[:, None]))
        ax.errorbar([i], [mean], yerr=[[mean - low], [high - mean]], color="black", capsize=6, linewidth=1.2)
        offsets = np.linspace(-0.15, 0.15, len(values)) if len(values) > 1 else np.zeros(1)
        ax.scatter(i + offsets, values, color="black", s=20, zorder=3)
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(list(groups), rotation=20, ha="right")
    ax.grid(True, axis="y", alpha=0.3)


def plot_compare_final(groups, colours, path):
    """metrics.png (a comparison's): final hard resets and deployed success rate per group."""
    fig, (resets_ax, success_ax) = plt.subplots(1, 2, figsize=(max(9, 2.4 * len(groups) + 3), 5), layout="constrained")
    draw_group_bars(resets_ax, groups, colours, lambda s: s["counters"]["hard_resets"])
    resets_ax.set_title("final hard resets", fontsize="medium")
    resets_ax.set_ylabel("hard resets")
    draw_group_bars(success_ax, groups, colours, lambda s: s["final_eval"]["success_rate"])
    success_ax.set_title("final deployed success rate", fontsize="medium")
    success_ax.set_ylabel("success rate")
    success_ax.set_ylim(0, 1.05)
    fig.suptitle("end of training per config group: bars = mean over seeds with its 95% bootstrap CI, dots = single seeds")
    save(fig, path)


def stepped_episodes(progress):
    """Steps and forward return of the forward episodes with at least one env
    step (a first action vetoed leaves an episode without a step)."""
    keep = progress["forward_steps"] > 0
    return progress["forward_steps"][keep], progress["episode_return"][keep]


def lives(progress):
    """Env steps (both agents) and forward reward collected from one hard reset
    to the next, for every completed life; the last, unfinished one is left out."""
    reward = progress["lifetime_reward_per_step"] * progress["env_steps"]
    ends = np.flatnonzero(progress["hard_reset"] > 0)
    steps_at = np.insert(progress["env_steps"][ends], 0, 0.0)
    reward_at = np.insert(reward[ends], 0, 0.0)
    return np.diff(steps_at), np.diff(reward_at)


def plot_compare_episodes(groups, colours, path):
    """episodes.png (a comparison's): steps and reward per episode against the episode
    index (the report's figures 7 and 8), a mean and band per group. Left: the
    forward episodes with a step. Right: lives, from one hard reset to the
    next, over both agents' steps (a status-quo run has one life per episode)."""
    fig, axes = plt.subplots(2, 2, figsize=(14, 7), sharex="col", layout="constrained")
    views = ((0, stepped_episodes, "forward episode with a step", ("episode", "episodes"),
              "forward steps", "forward return"),
             (1, lives, "life (hard reset to hard reset)", ("life", "lives"), "env steps", "forward reward"))
    windows = []
    for column, series, xlabel, (unit, units), steps_label, reward_label in views:
        # runs with none (e.g. no hard reset yet: no completed life) are left out of the panel
        per_run = {name: [v for v in (series(r["progress"]) for r in members) if len(v[0])]
                   for name, members in groups.items()}
        per_run = {name: runs for name, runs in per_run.items() if runs}
        if not per_run:
            axes[0, column].text(0.5, 0.5, f"no run has a completed {unit}", ha="center",
                                 transform=axes[0, column].transAxes)
            continue
        count = min(len(steps) for runs in per_run.values() for steps, _ in runs)
        index = np.arange(1, count + 1)
        window = max(1, round(SMOOTHING_FRACTION * count))
        windows.append(f"{window} {units}")
        for name, runs in per_run.items():
            label = group_label(name, groups[name])
            for row in (0, 1):
                curves = [moving_average(values[row][:count], window) for values in runs]
                draw_band(axes[row, column], index, curves, colours[name], label)
        axes[0, column].set_ylabel(f"{steps_label} per {unit}")
        axes[1, column].set_ylabel(f"{reward_label} per {unit}")
        axes[1, column].set_xlabel(xlabel)
    axes[0, 1].set_yscale("log")  # a reset-free life can be thousands of times longer than a fall
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    if not handles:
        handles, labels = axes[0, 1].get_legend_handles_labels()
    axes[0, 1].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    fig.suptitle("moving average (" + ", ".join(windows) + "): mean (line) and 95% bootstrap CI of the mean over seeds (band)")
    save(fig, path)


def write_comparison(runs, out_dir):
    """Comparison plots of several runs into out_dir."""
    if not runs:
        print("warning: no run has rows in progress.csv; no comparison plots", file=sys.stderr)
        return
    groups = group_runs(runs)
    colours = group_colours(groups)
    plot_compare_training(groups, colours, out_dir / "curves.png")
    plot_compare_final(groups, colours, out_dir / "metrics.png")
    plot_compare_paper_axes(groups, colours, out_dir / "paper_axes.png")
    plot_compare_episodes(groups, colours, out_dir / "episodes.png")
    if any(has_abort_falls(r) for r in runs):
        plot_compare_abort_falls(groups, colours, out_dir / "abort_falls.png")


def plot_compare_abort_falls(groups, colours, path):
    """abort_falls.png (a comparison's): abort-to-fall steps (all seeds pooled) and the share that fell, per group."""
    fig, delay_ax, share_ax = abort_falls_figure()
    pooled = {name: [post_abort_phases(r["progress"]) for r in members if has_abort_falls(r)]
              for name, members in groups.items()}
    every = np.concatenate([d for phases in pooled.values() for _, d, _, _ in phases] + [np.array([1.0])])
    bins = delay_bins(every[np.isfinite(every)])
    for name, phases in pooled.items():
        if not phases:  # no run of the group made an early abort
            continue
        delays = np.concatenate([d for _, d, _, _ in phases])
        falls = delays[np.isfinite(delays)]
        fell = np.concatenate([f for _, _, f, _ in phases])
        by_failure = np.concatenate([b for _, _, _, b in phases])
        if not len(fell):
            continue
        label = f"{group_label(name, groups[name])}\n{share_summary(fell, by_failure)}"
        if len(falls):
            delay_ax.hist(falls, bins=bins, histtype="step", linewidth=1.8, color=colours[name],
                          label=f"{label}, median {np.median(falls):g} steps")
        for flag, critic, style, _ in VETOERS:
            first = True
            for steps, _, f, b in phases:
                mine = b == flag
                if mine.any():
                    draw_share(share_ax, steps[mine], f[mine], colours[name],
                               f"{group_label(name, groups[name])}, aborts by the {critic}" if first else None, style)
                    first = False
    for ax in (delay_ax, share_ax):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize="small", frameon=False)
    fig.suptitle("after early aborts, per config group (all seeds; one share curve per seed and critic: solid after the failure critic, dotted after the reset critics alone)")
    save(fig, path)


# ----------------------------------------------------------------------------- experiments


def read_experiment(path):
    """Read experiment.json (or sweep.json with a grid) as `lnt sweep` writes it."""
    path = Path(path)
    report = read_json(path)
    for key in ("experiment", "cells"):
        if key not in report:
            raise PlotError(f'{path}: no "{key}": not the results of an experiment')
    return report


def experiment_subtitle(e):
    """Seeds, budget and tier, for every figure's title."""
    tier = f", tier {e['tier']}" if e.get("tier") else ""
    return f"{e['seeds']} seed{'' if e['seeds'] == 1 else 's'}, {e['total_steps']:,} env steps per run{tier}"


def series_of(report):
    """Cells as series over the first grid axis: {series label: [(x index, cell)]}, plus baseline cells."""
    axes = report["experiment"]["grid"]
    first = axes[0] if axes else None
    series, baselines = {}, []
    for cell in report["cells"]:
        if cell["baseline"] or first is None or first["key"] not in cell["grid"]:
            baselines.append(cell)
            continue
        rest = [f"{a['key'].split('.')[-1]}={cell['grid'][a['key']]}" for a in axes[1:] if a["key"] in cell["grid"]]
        label = " ".join([cell["config"]] + rest)
        series.setdefault(label, []).append((first["values"].index(cell["grid"][first["key"]]), cell))
    return first, series, baselines


def metric_panels(count):
    """A figure with `count` panels in up to three columns."""
    cols = min(3, count)
    rows = (count + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 4.2 * rows + 0.8), layout="constrained", squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def draw_metric(ax, metric, first, series, baselines, colours):
    """One metric: per series mean with CI error bars over the grid value, each seed a dot; baselines as bands."""
    name = metric["name"]
    title = metric["label"]
    if first is None:  # no grid: one point per cell, coloured by mode
        cells = baselines
        xs = np.arange(len(cells))
        modes = group_colours(dict.fromkeys(c.get("mode", c["cell"]) for c in cells))
        for x, cell in zip(xs, cells):
            m = cell["metrics"].get(name)
            if not m:
                continue
            colour = modes[cell.get("mode", cell["cell"])]
            ax.errorbar([x], [m["mean"]], yerr=error_of(m), fmt="o", color=colour, capsize=4)
            ax.plot(np.full(len(m["values"]), x) + 0.08, m["values"], ".", color=colour, alpha=0.5)
        for mode, colour in modes.items():
            ax.plot([], [], "o", color=colour, label=mode)
        ax.set_xticks(xs, [c["cell"] for c in cells], rotation=25, ha="right", fontsize="small")
        ax.set_xlim(-0.5, len(cells) - 0.5)  # every cell's slot, when only some have a value
    else:
        offsets = np.linspace(-0.1, 0.1, len(series)) if len(series) > 1 else [0.0]
        for offset, (label, points) in zip(offsets, series.items()):
            points = [(i, c["metrics"][name]) for i, c in sorted(points, key=lambda p: p[0]) if c["metrics"].get(name)]
            if not points:
                continue
            xs = np.array([i for i, _ in points]) + offset
            means = [m["mean"] for _, m in points]
            errors = np.hstack([error_of(m) for _, m in points])
            ax.errorbar(xs, means, yerr=errors, fmt="-o", color=colours[label], capsize=4, label=label)
            for x, (_, m) in zip(xs, points):
                ax.plot(np.full(len(m["values"]), x) + 0.04, m["values"], ".", color=colours[label], alpha=0.45)
        means = [m["mean"] for points in series.values() for _, c in points for m in [c["metrics"].get(name)] if m]
        low, high = (min(means), max(means)) if means else (0.0, 0.0)
        span = max(high - low, 1e-9 + 0.05 * max(abs(low), abs(high)))
        notes = []
        for cell in baselines:
            m = cell["metrics"].get(name)
            if not m:
                continue
            colour = colours[cell["cell"]]
            if means and not low - 3 * span <= m["mean"] <= high + 3 * span:
                # far off the grid's values: a line would squash them; its value is written instead
                low, high = interval_of(m)
                notes.append(f"{cell['config']} {m['mean']:.4g} [{low:.4g}, {high:.4g}]")
                ax.plot([], [], color=colour, linestyle="--", label=f"{cell['cell']} (baseline)")
                continue
            ax.axhline(m["mean"], color=colour, linestyle="--", linewidth=1.2, label=f"{cell['cell']} (baseline)")
            ax.axhspan(*interval_of(m), color=colour, alpha=0.12, linewidth=0)
        if notes:
            title = f"{metric['label']}\n(off the scale: {'; '.join(notes)})"
        ax.set_xticks(range(len(first["values"])), first["values"])
        ax.set_xlabel(first["key"])
    ax.set_title(title, fontsize="medium")
    ax.set_ylabel("\n".join(wrap(metric["doc"], 42)), fontsize="small")
    ax.grid(True, alpha=0.3)


def wrap(text, width):
    """Split text into lines of at most about width characters."""
    lines, line = [], ""
    for word in text.split():
        if line and len(line) + 1 + len(word) > width:
            lines.append(line)
            line = word
        else:
            line = f"{line} {word}".strip()
    return lines + ([line] if line else [])


def plot_experiment_metrics(report, colours, path):
    """metrics.png: every metric of the experiment against the grid value."""
    e = report["experiment"]
    first, series, baselines = series_of(report)
    fig, axes = metric_panels(len(e["metrics"]))
    for ax, metric in zip(axes, e["metrics"]):
        draw_metric(ax, metric, first, series, baselines, colours)
    handles, labels = axes[0].get_legend_handles_labels()
    if handles:
        axes[-1].legend(handles, labels, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", frameon=False)
    fig.suptitle(f"{e['title']}\nmean and 95% bootstrap CI over seeds (error bars), each seed a dot; {experiment_subtitle(e)}")
    save(fig, path)


def tasks_of(report):
    """The experiment's tasks (each cell's env), in the cells' order."""
    return list(dict.fromkeys(c["env"] for c in report["cells"]))


def panel_key(report):
    """How the panels of an experiment over several tasks tell cells apart: by mode when each task
    has one cell per mode (the same colour in every panel), else by cell. Returns {cell: key}."""
    pairs = [(c["env"], c.get("mode", c["cell"])) for c in report["cells"]]
    by_mode = len(set(pairs)) == len(pairs)
    return {c["cell"]: c.get("mode", c["cell"]) if by_mode else c["cell"] for c in report["cells"]}


def mode_colours(report):
    """One colour per panel key (see panel_key), the same in every task's panel."""
    return group_colours(dict.fromkeys(panel_key(report).values()))


def plot_experiment_curves(report, runs_by_cell, colours, path):
    """curves.png: the training panels with one mean curve and CI band per cell; one column per task
    when the experiment has several (each with its own scales), coloured by mode."""
    e = report["experiment"]
    tasks = tasks_of(report)
    if len(tasks) > 1:
        plot_curves_by_task(report, runs_by_cell, tasks, path)
        return
    runs = [r for members in runs_by_cell.values() for r in members]
    steps = np.linspace(0, min(r["progress"]["env_steps"][-1] for r in runs), COMPARE_POINTS)
    fig, reward_ax, resets_ax, falls_ax = training_figure()
    for cell, members in runs_by_cell.items():
        draw_group_training(reward_ax, resets_ax, falls_ax, steps, members, colours[cell], group_label(cell, members))
    style_panels(reward_ax, resets_ax, falls_ax)
    key = [Line2D([], [], color="grey", label="forward episodes (moving avg.)"),
           Line2D([], [], color="grey", linestyle="--", label="deployed evaluation\n(return / horizon)"),
           Rectangle((0, 0), 1, 1, color="grey", alpha=0.3, label=CI_LABEL)]
    handles, _ = reward_ax.get_legend_handles_labels()
    reward_ax.legend(handles=handles + key, loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", frameon=False)
    fig.suptitle(f"{e['title']}\nlearning curves: mean (line) and 95% bootstrap CI of the mean (band); "
                 f"{experiment_subtitle(e)}")
    save(fig, path)


def plot_curves_by_task(report, runs_by_cell, tasks, path):
    """curves.png of an experiment over several tasks: a column of the three training panels per task."""
    e = report["experiment"]
    modes = mode_colours(report)
    key_of = panel_key(report)
    cell_of = {c["cell"]: c for c in report["cells"]}
    fig, axes = plt.subplots(3, len(tasks), figsize=(max(11.0, 3.6 * len(tasks) + 1.6), 8.5), layout="constrained",
                             squeeze=False)
    for column, task in enumerate(tasks):
        reward_ax, resets_ax, falls_ax = axes[:, column]
        cells = {name: members for name, members in runs_by_cell.items() if cell_of[name]["env"] == task}
        runs = [r for members in cells.values() for r in members]
        steps = np.linspace(0, min(r["progress"]["env_steps"][-1] for r in runs), COMPARE_POINTS)
        for name, members in cells.items():
            draw_group_training(reward_ax, resets_ax, falls_ax, steps, members, modes[key_of[name]], key_of[name])
        reward_ax.set_title(task, fontsize="medium")
        for ax in (resets_ax, falls_ax):
            ax.set_ylim(bottom=0)
        falls_ax.set_xlabel("environment steps")
        for ax in axes[:, column]:
            ax.grid(True, alpha=0.3)
            ax.ticklabel_format(axis="x", style="sci", scilimits=(0, 0))
    axes[0, 0].set_ylabel("average step reward")
    axes[1, 0].set_ylabel("cumulative hard resets")
    axes[2, 0].set_ylabel("cumulative visits of\nirreversible states")
    key = [Line2D([], [], color=colour, label=mode) for mode, colour in modes.items()]
    key += [Line2D([], [], color="grey", linestyle="--", label="deployed evaluation\n(return / horizon)"),
            Rectangle((0, 0), 1, 1, color="grey", alpha=0.3, label=CI_LABEL)]
    axes[0, -1].legend(handles=key, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", frameon=False)
    fig.suptitle(f"{e['title']}\nlearning curves per task: mean (line) and 95% bootstrap CI of the mean (band)\n"
                 f"{experiment_subtitle(e)}")
    save(fig, path)


def plot_experiment_paper_axes(report, runs_by_cell, colours, path):
    """paper_axes.png: deployed return against cumulative hard resets per cell, a panel per task (coloured
    by mode when the experiment has several tasks, as curves.png), with each task's idle return."""
    e = report["experiment"]
    tasks = tasks_of(report)
    env_of = {c["cell"]: c["env"] for c in report["cells"]}
    modes, key_of = mode_colours(report), panel_key(report)
    panels = []
    for task in tasks:
        curves = []
        for cell, members in runs_by_cell.items():
            if env_of[cell] != task:
                continue
            if len(tasks) > 1:
                curves.append((key_of[cell], members, modes[key_of[cell]]))
            else:
                curves.append((group_label(cell, members), members, colours[cell]))
        if any(has_evaluations(r) for _, members, _ in curves for r in members):
            panels.append((task, curves))
    if not panels:
        return
    plot_paper_panels(panels, path, f"{e['title']}\ndeployed return against cumulative hard resets per cell; "
                      f"{experiment_subtitle(e)}\n{SEED_CURVES}")


def draw_trade_off(ax, groups, names, first, colours, colour_of=None):
    """Each group's cells as points, mean and CI both ways, joined in grid order."""
    for label, points in groups:
        xs, ys = [], []
        colour = colour_of(label) if colour_of else colours[label]
        for index, cell in sorted(points, key=lambda p: -1 if p[0] is None else p[0]):
            mx, my = cell["metrics"].get(names[0]), cell["metrics"].get(names[1])
            if not mx or not my:
                continue
            ax.errorbar(mx["mean"], my["mean"], xerr=error_of(mx), yerr=error_of(my), fmt="o", color=colour,
                        capsize=3)
            if index is not None:
                ax.annotate(f"{first['key'].split('.')[-1]}={first['values'][index]}", (mx["mean"], my["mean"]),
                            textcoords="offset points", xytext=(6, 6), fontsize="small")
            xs.append(mx["mean"])
            ys.append(my["mean"])
        ax.plot(xs, ys, "-" if len(xs) > 1 else "o", color=colour, alpha=0.6, label=label)
    ax.grid(True, alpha=0.3)


def plot_experiment_trade_off(report, colours, path):
    """trade_off.png: the experiment's two trade-off metrics per cell, mean and CI both ways; one panel
    per task when the experiment has several (each with its own scales), coloured by mode."""
    e = report["experiment"]
    names = e["trade_off"]
    docs = {m["name"]: m for m in e["metrics"]}
    first, series, baselines = series_of(report)
    groups = list(series.items()) + [(c["cell"], [(None, c)]) for c in baselines]
    tasks = tasks_of(report)
    xlabel = docs[names[0]]["doc"] if names[0] in docs else names[0]
    ylabel = docs[names[1]]["doc"] if names[1] in docs else names[1]
    title = f"{e['title']}: {names[1]} against {names[0]}\nmean and 95% bootstrap CI over seeds; {experiment_subtitle(e)}"
    if len(tasks) == 1:
        fig, ax = plt.subplots(figsize=(8.5, 6), layout="constrained")
        draw_trade_off(ax, groups, names, first, colours)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize="small", frameon=False)
        ax.set_title(title, fontsize="medium")
        save(fig, path)
        return
    modes = mode_colours(report)
    env_of = {label: points[0][1]["env"] for label, points in groups}
    key_of = panel_key(report)
    mode_of = {label: key_of[points[0][1]["cell"]] for label, points in groups}
    fig, axes = metric_panels(len(tasks))
    for ax, task in zip(axes, tasks):
        draw_trade_off(ax, [g for g in groups if env_of[g[0]] == task], names, first, colours,
                       colour_of=lambda label: modes[mode_of[label]])
        ax.set_title(task, fontsize="medium")
        ax.set_xlabel(names[0])
        ax.set_ylabel(names[1])
    key = [Line2D([], [], color=colour, marker="o", label=mode) for mode, colour in modes.items()]
    axes[-1].legend(handles=key, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small", frameon=False)
    fig.suptitle(f"{title}\nx: {xlabel}; y: {ylabel}", fontsize="medium")
    save(fig, path)


def write_experiment(json_path, out_dir):
    """The figures of an experiment: metrics, learning curves and the trade-off."""
    report = read_experiment(json_path)
    base = Path(json_path).parent
    if not report["cells"]:
        print("warning: no run of the experiment has finished; no figures", file=sys.stderr)
        return
    first, series, baselines = series_of(report)
    colours = group_colours(list(series) + [c["cell"] for c in baselines])  # per series in metrics, trade-off
    cell_colours = group_colours([c["cell"] for c in report["cells"]])  # per cell in the curves
    plot_experiment_metrics(report, colours, out_dir / "metrics.png")
    runs_by_cell = {}
    for cell in report["cells"]:
        members = [run for run in (load_run(base / name) for name in cell["runs"]) if has_rows(run)]
        if members:
            runs_by_cell[cell["cell"]] = members
    if runs_by_cell:
        plot_experiment_curves(report, runs_by_cell, cell_colours, out_dir / "curves.png")
        plot_experiment_paper_axes(report, runs_by_cell, cell_colours, out_dir / "paper_axes.png")
    if report["experiment"].get("trade_off"):
        plot_experiment_trade_off(report, colours, out_dir / "trade_off.png")


# ----------------------------------------------------------------------------- command line


def parse_args(argv):
    """The command line: run folders and --out."""
    parser = argparse.ArgumentParser(description="Plot lnt run folders; compare several into --out.")
    parser.add_argument("run_dirs", nargs="*", metavar="RUN_DIR", help="a run folder (progress.csv, summary.json)")
    parser.add_argument("--experiment", metavar="EXPERIMENT_JSON", help="an experiment's results: its figures")
    parser.add_argument("--out", metavar="OUT_DIR",
                        help="where the plots go instead of each RUN_DIR/plots: one run's into OUT_DIR, several "
                        "runs' into OUT_DIR/RUN and their comparison into OUT_DIR (needed with several runs)")
    parser.add_argument("--compare-only", action="store_true", help="write the comparison plots only")
    return parser.parse_args(argv)


def has_rows(run):
    """True if the run has progress rows; warns and returns False otherwise."""
    if len(run["progress"]["episode"]):
        return True
    print(f"warning: {run['dir'] / 'progress.csv'} has no rows; skipping this run", file=sys.stderr)
    return False


def main(argv=None):
    """Load every run folder, then write the single-run and comparison plots."""
    args = parse_args(argv)
    try:
        if args.experiment:
            if not args.out:
                raise PlotError("--out OUT_DIR is needed with --experiment")
            write_experiment(args.experiment, Path(args.out))
            return 0
        if not args.run_dirs:
            raise PlotError("give run folders, or --experiment EXPERIMENT_JSON")
        if len(args.run_dirs) > 1 and not args.out:
            raise PlotError("--out OUT_DIR is needed when several run folders are given")
        runs = [run for run in map(load_run, args.run_dirs) if has_rows(run)]
        if not args.compare_only:
            # with --out, no run's own plots/ is touched: one run's go into OUT, several into OUT/RUN
            for run in runs:
                if not args.out:
                    write_run_plots(run)
                elif len(args.run_dirs) == 1:
                    write_run_plots(run, Path(args.out))
                else:
                    write_run_plots(run, Path(args.out) / run["dir"].name)
        if len(args.run_dirs) > 1:
            write_comparison(runs, Path(args.out))
    except PlotError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"error: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
