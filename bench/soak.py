#!/usr/bin/env python3
"""Soak benchmark: one long `lnt train`, its resident memory sampled as it runs.

    bench/soak.py LNT_BINARY CONFIG [key=value ...] [--every SECONDS]
    bench/soak.py --report RUN_DIR      # the figures again, from its soak.csv

Writes soak.csv (seconds, env_steps, rss_mib) into the run folder and prints
the RSS at 10%, 50% and 100% of the run's env steps, the env step at which
every replay buffer is full, and the least-squares slope of RSS after that
(MiB per 100,000 env steps). Memory that stays flat once the buffers are full
has a slope near zero.
"""
import csv
import subprocess
import sys
import time
import tomllib
from pathlib import Path


def rss_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def buffers_full_at(folder, config):
    """The first env step at which each agent has stored buffer_size transitions."""
    need = {"forward": config["forward"]["buffer_size"]}
    if config["lnt"]["mode"] == "lnt":
        need["reset"] = config["reset"]["buffer_size"]
    stored = {"forward": 0, "reset": 0}
    with open(folder / "progress.csv") as f:
        for row in csv.DictReader(f):
            stored["forward"] += int(row["forward_steps"])
            stored["reset"] += int(row["reset_steps"])
            if all(stored[a] >= n for a, n in need.items()):
                return int(row["env_steps"])
    return None


def main():
    args = sys.argv[1:]
    if args[:1] == ["--report"] and len(args) == 2:
        folder = Path(args[1])
        rows = list(csv.DictReader(open(folder / "soak.csv")))
        table = [(float(r["seconds"]), int(r["env_steps"]), float(r["rss_mib"])) for r in rows]
        table = [r for r in table if r[2] == r[2]]
        report(folder, tomllib.load(open(folder / "config.toml", "rb")), table)
        return
    every = 1.0
    if "--every" in args:
        i = args.index("--every")
        every = float(args[i + 1])
        del args[i : i + 2]
    if len(args) < 2:
        sys.exit(__doc__)
    binary, rest = args[0], args[1:]
    process = subprocess.Popen([binary, "train", *rest, "--no-progress", "--no-plots"], stdout=subprocess.PIPE, text=True)
    samples, start = [], time.monotonic()
    while process.poll() is None:
        time.sleep(every)
        try:
            rss = rss_mib(process.pid)
        except OSError:
            break
        if rss == rss:  # a process that is exiting has no VmRSS any more
            samples.append((time.monotonic() - start, rss))
    out = process.stdout.read()
    if process.returncode != 0:
        sys.exit(f"soak: lnt train exited {process.returncode}\n{out}")
    folder = Path(out.split("run folder: ", 1)[1].split("\n", 1)[0])
    config = tomllib.load(open(folder / "config.toml", "rb"))
    # env steps at each sample, from progress.csv's wall clock
    rows = list(csv.DictReader(open(folder / "progress.csv")))
    walls = [float(r["wall_seconds"]) for r in rows]
    steps = [int(r["env_steps"]) for r in rows]
    table = []
    j = 0
    for t, rss in samples:
        while j + 1 < len(walls) and walls[j + 1] <= t:
            j += 1
        table.append((t, steps[j] if walls and walls[j] <= t else 0, rss))
    with open(folder / "soak.csv", "w") as f:
        f.write("seconds,env_steps,rss_mib\n")
        for t, s, rss in table:
            f.write(f"{t:.1f},{s},{rss:.1f}\n")
    report(folder, config, table)


def report(folder, config, table):
    total = table[-1][1]
    print(f"soak: {folder}: {total} env steps in {table[-1][0]:.0f} s, {len(table)} samples")
    for share in (0.1, 0.5, 1.0):
        at = min(table, key=lambda r: abs(r[1] - share * total))
        print(f"  RSS at {share:>4.0%} of the run (step {at[1]}): {at[2]:.1f} MiB")
    full = buffers_full_at(folder, config)
    after = [(s, rss) for _, s, rss in table if full is not None and s >= full]
    if len(after) < 3:
        print("  the replay buffers did not fill: no slope")
        return
    n = len(after)
    mx = sum(s for s, _ in after) / n
    my = sum(r for _, r in after) / n
    slope = sum((s - mx) * (r - my) for s, r in after) / sum((s - mx) ** 2 for s, _ in after)
    print(f"  buffers full at step {full}; RSS after that: {min(r for _, r in after):.1f}-{max(r for _, r in after):.1f} MiB, "
          f"slope {slope * 1e5:+.3f} MiB per 100,000 env steps over {n} samples")

if __name__ == "__main__":
    main()
