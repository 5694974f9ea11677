#!/usr/bin/env python3
"""How a whole centering run scales with threads: `anv1 center --dof 2 --start top-left --seed 1
--generations 50` timed at --threads 1 and at --threads T, the two alternating round by round (the order
flipping each round) so that load from other processes hits both alike. The scaling is the ratio within a
round; its median and best are printed with every round. Each run's generations.csv is checked to be the
same at every thread count (less its seconds column): the speed-up must not change the run.

Usage: center_threads.py ANV1_CLI [--threads T] [--rounds N] [--generations G] [--out DIR]
Prints JSON on stdout.
"""
import argparse
import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run(cli, threads, generations, out):
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = [cli, "center", "--dof", "2", "--start", "top-left", "--seed", "1", "--generations", str(generations),
           "--threads", str(threads), "--out", out]
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    seconds = time.perf_counter() - t0
    with open(os.path.join(out, "generations.csv"), newline="") as f:
        rows = [{k: v for k, v in r.items() if k != "seconds"} for r in csv.DictReader(f)]
    return seconds, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("cli")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--generations", type=int, default=50)
    p.add_argument("--out", default=None, help="scratch folder (default: a temporary one)")
    a = p.parse_args()
    if a.threads < 2 or a.rounds < 1 or a.generations < 1:
        p.error("--threads must be >= 2, --rounds and --generations >= 1")
    scratch = a.out or tempfile.mkdtemp(prefix="center_threads-")
    rounds, reference = [], None
    for r in range(a.rounds):
        order = [1, a.threads] if r % 2 == 0 else [a.threads, 1]
        seconds = {}
        for t in order:
            s, rows = run(a.cli, t, a.generations, os.path.join(scratch, f"t{t}"))
            if reference is None:
                reference = rows
            elif rows != reference:
                sys.exit(f"center_threads: --threads {t} gave another run than --threads {order[0]}")
            seconds[t] = s
        rounds.append({"seconds_1": round(seconds[1], 3), f"seconds_{a.threads}": round(seconds[a.threads], 3),
                       "scaling": round(seconds[1] / seconds[a.threads], 3)})
        print(json.dumps({"round": r + 1, **rounds[-1]}), file=sys.stderr)
    scaling = [x["scaling"] for x in rounds]
    print(json.dumps({
        "command": f"anv1 center --dof 2 --start top-left --seed 1 --generations {a.generations} --threads T",
        "threads": a.threads, "generations_rows": len(reference), "same_run_at_every_thread_count": True,
        "rounds": rounds,
        "seconds_1_median": round(statistics.median(x["seconds_1"] for x in rounds), 3),
        f"seconds_{a.threads}_median": round(statistics.median(x[f"seconds_{a.threads}"] for x in rounds), 3),
        "scaling_median": round(statistics.median(scaling), 3), "scaling_best": max(scaling)}, indent=1))
    if a.out is None:
        shutil.rmtree(scratch)


if __name__ == "__main__":
    main()
