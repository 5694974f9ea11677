#!/usr/bin/env python3
"""Capable fraction of a `flappy compare` folder, from its per-run CSVs: per algorithm, the share of
seeds whose best bird passed >= 50 and >= 200 pipes in any generation (the best_pipes column), and the
summary's ratio. Usage: tools/capable_fraction.py DIR [DIR ...]"""
import csv
import glob
import json
import os
import re
import sys


def capable(folder):
    out = {}
    for algo in ("anv1", "batchu"):
        best = []
        for path in sorted(glob.glob(os.path.join(folder, f"{algo}_seed*.csv"))):
            if not re.fullmatch(rf"{algo}_seed\d+\.csv", os.path.basename(path)):
                continue
            with open(path, newline="") as f:
                best.append(max(float(row["best_pipes"]) for row in csv.DictReader(f)))
        n = len(best)
        out[algo] = {"seeds": n,
                     "capable_50": sum(b >= 50 for b in best) / n if n else None,
                     "capable_200": sum(b >= 200 for b in best) / n if n else None}
    with open(os.path.join(folder, "summary.json")) as f:
        out["ratio"] = json.load(f)["ratio"]
    return out


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for d in sys.argv[1:]:
        print(d, json.dumps(capable(d)))
