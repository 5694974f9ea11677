#!/usr/bin/env python3
"""The final returns of a sweep's results.json as a Markdown table (the README's): per method and
environment, the mean over seeds and each seed's value, with generations and wall seconds.

    python bench/python/larger_tasks/table.py OUT/results.json
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def table(data: dict) -> str:
    envs, methods = data["envs"], data["methods"]
    head = "| method | " + " | ".join(f"{e}: final return, mean (per seed)" for e in envs) + " |"
    lines = [head, "|---|" + "---:|" * len(envs)]
    for m in methods:
        cells = []
        for e in envs:
            runs = sorted((r for r in data["runs"] if r["method"] == m and r["env"] == e), key=lambda r: r["seed"])
            if not runs:
                cells.append("-")
                continue
            finals = [r["final_return"] for r in runs]
            cells.append(f"**{np.mean(finals):.1f}** ({', '.join(f'{v:.1f}' for v in finals)}); "
                         f"{np.mean([r['generations'] for r in runs]):.0f} gens, "
                         f"{np.mean([r['wall_seconds'] for r in runs]):.0f} s")
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", type=Path)
    data = json.loads(p.parse_args(argv).results.read_text())
    print(table(data))
    budget = ", ".join(f"{e} {b:,} steps" for e, b in data["budget"].items())
    episodes = ", ".join(f"{e} {n}" for e, n in data["final_episodes"].items())
    jobs = sorted({i["jobs"] for i in data["invocations"]})
    print(f"\nBudget per run: {budget}; final return over fresh episodes: {episodes}; seeds "
          f"{', '.join(map(str, data['seeds']))}. Sweep: {data['wall_seconds']:.0f} s wall in "
          f"{len(data['invocations'])} invocation(s) of {'/'.join(map(str, jobs))} jobs, "
          f"{data['cpu_seconds']:.0f} s CPU in the runs.")
    print("Versions: " + ", ".join(f"{k} {v}" for k, v in data["versions"].items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
