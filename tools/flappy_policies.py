#!/usr/bin/env python3
"""`anv1 flappy train` for every algorithm x control net x seed, and the table of how often a run
learns the game with each (docs/flappy.md, "With a recurrent net").

    tools/flappy_policies.py build/apps/anv1/anv1 runs/flappy-policies --seeds 30 --jobs 2

Each run goes to OUT/<algo>-<policy>/s<seed> with --threads 1 and --generations 75 (a folder already
holding a finished run is read, not rerun); the jobs of the configurations alternate, so that a shared
machine slows each alike. Per configuration the table gives the runs whose best bird passed >= 50
pipes in some generation and in the last one (summary.json's best_pipes_any_generation and
final_best_pipes), the median of the last generation's best pipes, and the mean seconds per run.
"""
import argparse
import concurrent.futures
import json
import os
import statistics
import sys

from cli_runs import run_once

LEARNED = 50  # pipes: the threshold of `flappy compare`'s capable_fraction


def run(anv1, d, algo, policy, seed, generations):
    run_once([anv1, "flappy", "train", "--algo", algo, "--policy", policy, "--seed", str(seed), "--threads", "1",
              "--generations", str(generations), "--quiet", "--out", d], d)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("anv1")
    p.add_argument("out")
    p.add_argument("--seeds", type=int, default=30, help="seeds 1..N")
    p.add_argument("--generations", type=int, default=75)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--algos", nargs="+", default=["anv1", "anv2"])
    p.add_argument("--policies", nargs="+", default=["feedforward", "recurrent"])
    a = p.parse_args()
    configs = [(algo, policy) for algo in a.algos for policy in a.policies]
    seeds = range(1, a.seeds + 1)
    where = lambda algo, policy, seed: os.path.join(a.out, f"{algo}-{policy}", f"s{seed}")
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        for f in [pool.submit(run, a.anv1, where(c[0], c[1], s), c[0], c[1], s, a.generations)
                  for s in seeds for c in configs]:
            f.result()
    print(f"| algo | policy | best >= {LEARNED} pipes in some generation | in the last | "
          "median best pipes, last generation | s per run |")
    print("|---|---|---|---|---|---|")
    for algo, policy in configs:
        runs = [json.load(open(os.path.join(where(algo, policy, s), "summary.json"))) for s in seeds]
        some = sum(r["best_pipes_any_generation"] >= LEARNED for r in runs)
        last = sum(r["final_best_pipes"] >= LEARNED for r in runs)
        median = statistics.median(r["final_best_pipes"] for r in runs)
        secs = statistics.mean(r["seconds"] for r in runs)
        print(f"| {algo} | {policy} | {some} of {len(runs)} | {last} of {len(runs)} | {median:g} | {secs:.1f} |")


if __name__ == "__main__":
    sys.exit(main())
