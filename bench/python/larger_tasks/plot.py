#!/usr/bin/env python3
"""PNG plots of a sweep's results.json: per environment, the mean over seeds of each generation's best
return, against the generation (left) and against the environment steps used (right: the methods'
populations differ, so a generation is not the same cost for all of them).

    python bench/python/larger_tasks/plot.py OUT/results.json [--out DIR]   # writes DIR/<env>.png
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def mean_per_generation(runs: list[dict]) -> np.ndarray:
    """Mean over seeds of the best return of generation g, for the generations every seed reached."""
    n = min(r["generations"] for r in runs)
    return np.mean([r["best_per_generation"][:n] for r in runs], axis=0)


def mean_over_steps(runs: list[dict], grid: np.ndarray) -> np.ndarray:
    """Mean over seeds of the best return of the last generation finished by each step count in grid
    (NaN before every seed has finished one)."""
    values = []
    for r in runs:
        steps = np.asarray(r["steps_per_generation"])
        best = np.asarray(r["best_per_generation"])
        k = np.searchsorted(steps, grid, side="right") - 1
        values.append(np.where(k >= 0, best[np.clip(k, 0, None)], np.nan))
    return np.mean(values, axis=0)


def plot_env(env: str, runs: list[dict], methods: list[str], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (by_gen, by_steps) = plt.subplots(1, 2, figsize=(12, 4.5))
    budget = max(r["budget"] for r in runs)
    grid = np.linspace(0, budget, 400)
    for m in methods:
        mine = [r for r in runs if r["method"] == m]
        if not mine:
            continue
        label = f"{m} (pop {mine[0]['population']})"
        by_gen.plot(mean_per_generation(mine), label=label)
        by_steps.plot(grid, mean_over_steps(mine, grid), label=label)
    seeds = sorted({r["seed"] for r in runs})
    by_gen.set(xlabel="generation", ylabel=f"best return of the generation, mean of {len(seeds)} seeds",
               title=f"{env}: per generation")
    by_steps.set(xlabel="environment steps used", title=f"{env}: per environment step (budget {budget:,})")
    for ax in (by_gen, by_steps):
        ax.grid(alpha=0.3)
    by_gen.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("results", type=Path)
    p.add_argument("--out", type=Path, help="folder for the PNGs (default: the results' folder)")
    a = p.parse_args(argv)
    data = json.loads(a.results.read_text())
    out = a.out or a.results.parent
    out.mkdir(parents=True, exist_ok=True)
    for env in data["envs"]:
        path = out / f"{env}.png"
        plot_env(env, [r for r in data["runs"] if r["env"] == env], data["methods"], path)
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
