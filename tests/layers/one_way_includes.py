#!/usr/bin/env python3
"""The library's folders include each other one way only: fails, naming the files, when a folder of
include/lnt or src includes a header of a folder that includes one of its own (envs/mujoco and
envs/box2d count as envs). Run by ctest (label unit); docs/architecture.md cites it."""
import collections
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..")
include = re.compile(r'#include "lnt/([a-z_0-9]+)/')
# folder -> folder it includes -> the files that do
edges = collections.defaultdict(lambda: collections.defaultdict(list))
for base in ("include/lnt", "src"):
    top = os.path.join(root, base)
    for folder, _, files in os.walk(top):
        layer = os.path.relpath(folder, top).split(os.sep)[0]
        if layer == ".":
            continue
        for name in files:
            path = os.path.join(folder, name)
            with open(path, errors="replace") as text:
                for line in text:
                    match = include.match(line)
                    if match and match.group(1) != layer:
                        edges[layer][match.group(1)].append(os.path.relpath(path, root))

two_way = [(a, b) for a in sorted(edges) for b in sorted(edges[a]) if a < b and a in edges.get(b, {})]
for a, b in two_way:
    print(f"{a} and {b} include each other:")
    print(f"  {a} -> {b}: " + ", ".join(sorted(set(edges[a][b]))))
    print(f"  {b} -> {a}: " + ", ".join(sorted(set(edges[b][a]))))
if not edges:
    print("no includes found under include/lnt and src: wrong source folder?")
    sys.exit(1)
print(f"{len(edges)} folders, {sum(len(v) for v in edges.values())} one-way arrows, {len(two_way)} two-way")
sys.exit(1 if two_way else 0)
