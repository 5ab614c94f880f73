#!/usr/bin/env python3
"""The real-time loop beside the synchronous one, run by run, from a sweep of
experiments/real-time-cheetah.toml (its folder, or its archive in results/):
the control clock's latency and misses, the updates per env step the learner
achieved, and the deployed and idle returns at the same env steps.

    python3 bench/real_time_table.py results/real-time-cheetah > results/real-time-cheetah/real_time.md
"""
import json
import pathlib
import sys


def rows(folder):
    for summary_path in sorted(pathlib.Path(folder).glob("*/summary.json")):
        s = json.loads(summary_path.read_text())
        rt = s.get("real_time")
        yield {
            "run": summary_path.parent.name,
            "loop": f"real time, {rt['control_hz']:g} Hz" if rt else "synchronous",
            "seed": s["seed"],
            "steps": s["counters"]["env_steps"],
            "wall": s["wall_seconds"],
            "hard_resets": s["counters"]["hard_resets"],
            "eval": s["final_eval"]["mean_return"],
            "idle": s["idle_eval"]["mean_return"],
            "rt": rt,
        }


def table(folder):
    lines = [
        "| loop | seed | env steps | wall s | latency p50 / p99 / max ms | missed ticks | late ticks | holds "
        "| period p99 / max ms | updates per env step, forward / reset | due updates run | hard resets "
        "| deployed return | idle |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in sorted(rows(folder), key=lambda r: (r["rt"] is not None, r["seed"])):
        rt = r["rt"]
        if rt:
            lat, per, agents = rt["latency_ms"], rt["period_ms"], rt["learner"]["agents"]
            clock = (f"{lat['p50']:.2f} / {lat['p99']:.2f} / {lat['max']:.2f} | {rt['missed_ticks']} | "
                     f"{rt['late_ticks']} | {rt['holds']} | {per['p99']:.2f} / {per['max']:.2f} | "
                     f"{agents['forward']['updates_per_env_step']:.3f} / {agents['reset']['updates_per_env_step']:.3f} | "
                     f"{rt['learner']['share_of_due_updates_run']:.1%}")
        else:
            clock = "- | - | - | - | - | - | 100% (each step waits for them)"
        lines.append(f"| {r['loop']} | {r['seed']} | {r['steps']:,} | {r['wall']:,.0f} | {clock} | "
                     f"{r['hard_resets']} | {r['eval']:.1f} | {r['idle']:.1f} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    sys.stdout.write(table(sys.argv[1] if len(sys.argv) > 1 else "results/real-time-cheetah"))
