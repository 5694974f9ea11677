#!/usr/bin/env python3
"""Whole runs over MPI ranks: `anv1 flappy compare --seeds N` run three ways in interleaved rounds (1 rank
without MPI on 1 thread, the reference; `mpirun -np 1 ... --mpi`; `mpirun -np 2 ... --mpi`, each rank 1
thread), checked to give the same numbers, and timed. Prints JSON: wall seconds per way and round, the
2-rank efficiency (reference / (2 x 2-rank time)) per round and its median, and a projection (a model fed
by these measurements, not a measurement) of 100 seeds on 64 ranks.

    bench/mpi_sweep/run.py [--cli build/apps/anv1/anv1] [--seeds 10] [--rounds 3] [--projected-seeds 100]
                           [--projected-ranks 64] [compare flags after --, e.g. -- --generations 75]
"""
import argparse
import csv
import json
import os
import random
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def run(cmd, env=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    if p.returncode != 0:
        sys.exit("bench: %s failed (%d): %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-400:]))
    return time.monotonic() - t0


def csv_without_seconds(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    col = rows[0].index("seconds")
    return [r[:col] + r[col + 1:] for r in rows]


def unit_compute_seconds(path):
    with open(path) as f:
        return sum(float(r["seconds"]) for r in csv.DictReader(f))


def same_results(a, b):
    sa, sb = (json.load(open(os.path.join(d, "summary.json"))) for d in (a, b))
    if sa["per_seed"] != sb["per_seed"] or sa["ratio"] != sb["ratio"] or sa["learning"] != sb["learning"]:
        return False
    return all(csv_without_seconds(os.path.join(a, f)) == csv_without_seconds(os.path.join(b, f))
               for f in os.listdir(a) if f.endswith(".csv"))


def list_schedule(durations, slots):
    """Makespan of handing `durations` out in order, each to the slot that frees first."""
    free = [0.0] * slots
    for d in durations:
        i = min(range(slots), key=free.__getitem__)
        free[i] += d
    return max(free)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cli", default="build/apps/anv1/anv1")
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--projected-seeds", type=int, default=100)
    ap.add_argument("--projected-ranks", type=int, default=64)
    ap.add_argument("extra", nargs="*", help="more flappy compare flags (after --)")
    a = ap.parse_args()
    if a.seeds < 1 or a.rounds < 1:
        sys.exit("bench: --seeds and --rounds must be at least 1")
    mpirun = [a.mpirun, "--oversubscribe", "--bind-to", "none"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    base = [a.cli, "flappy", "compare", "--seeds", str(a.seeds), "--threads", "1", "--quiet"] + a.extra
    ways = {"reference_1_rank": lambda out: base + ["--out", out],
            "mpi_1_rank": lambda out: mpirun + ["-np", "1"] + base + ["--mpi", "--out", out],
            "mpi_2_ranks": lambda out: mpirun + ["-np", "2"] + base + ["--mpi", "--out", out]}
    seconds = {w: [] for w in ways}
    tmp = tempfile.mkdtemp(prefix="anv1-mpi-sweep-")
    try:
        last = {}
        for r in range(a.rounds):
            order = list(ways) if r % 2 == 0 else list(reversed(ways))  # interleaved, the order alternating
            for w in order:
                out = os.path.join(tmp, "%s_%d" % (w, r))
                seconds[w].append(run(ways[w](out)))
                last[w] = out
        ref = last["reference_1_rank"]
        identical = all(same_results(ref, last[w]) for w in ways if w != "reference_1_rank")
        mpi2 = json.load(open(os.path.join(last["mpi_2_ranks"], "summary.json")))["mpi"]
        # Each run's compute (its CSV's seconds) in the reference, by algorithm, and the 2-rank job's cost per
        # run beyond it (hand-out, the run's files to rank 0 and their writes), for the projection.
        runs = sorted(f[:-4] for f in os.listdir(ref) if f.endswith(".csv"))
        compute = {f: unit_compute_seconds(os.path.join(ref, f + ".csv")) for f in runs}
        anv = [compute[f] for f in runs if not f.startswith("batchu")]
        batchu = [compute[f] for f in runs if f.startswith("batchu")]
        # summary.json's per-run lists are seed-major: each seed's ANv run, then its baseline run.
        seed_major = sorted(runs, key=lambda f: (int(f.split("_seed")[1]), f.startswith("batchu")))
        overhead = max(0.0, statistics.median(w - compute[f] for w, f in zip(mpi2["seconds_per_run"], seed_major)))
        rng = random.Random(0xbeef)
        projections = []
        for _ in range(200):
            d = [rng.choice(anv) + overhead for _ in range(a.projected_seeds)] + \
                [rng.choice(batchu) + overhead for _ in range(a.projected_seeds)]
            makespan = list_schedule(d, a.projected_ranks)
            projections.append(sum(d) / (a.projected_ranks * makespan))
        projections.sort()
        eff = [seconds["reference_1_rank"][r] / (2 * seconds["mpi_2_ranks"][r]) for r in range(a.rounds)]
        report = {
            "benchmark": "flappy compare --seeds %d, whole runs over MPI ranks" % a.seeds,
            "command": " ".join(base),
            "rounds": a.rounds,
            "seconds": seconds,
            "median_seconds": {w: statistics.median(v) for w, v in seconds.items()},
            "efficiency_2_ranks_per_round": eff,
            "efficiency_2_ranks": statistics.median(eff),
            "efficiency_2_ranks_goal": 0.9,
            "identical_results": identical,
            "runs_per_rank_2_ranks": mpi2["runs_per_rank"],
            "run_compute_seconds": {"anv_side_median": statistics.median(anv), "baseline_median": statistics.median(batchu)},
            "per_run_overhead_seconds": overhead,
            "projection": {
                "seeds": a.projected_seeds, "ranks": a.projected_ranks, "runs": 2 * a.projected_seeds,
                "efficiency_median": statistics.median(projections),
                "efficiency_5_95": [projections[len(projections) // 20], projections[-len(projections) // 20 - 1]],
                "model": "200 draws: each run's compute drawn from the reference's runs of its algorithm, plus the measured "
                         "per-run overhead of the 2-rank job; handed out in the CLI's order (the ANv side's runs first), "
                         "each to the first free rank; efficiency = total work / (ranks x makespan). Leaves out "
                         "rank 0's message handling at 64 ranks and a network slower than shared memory."},
            "host": {"cpus": os.cpu_count(), "load_average": os.getloadavg()},
        }
        print(json.dumps(report, indent=2))
        if not identical:
            sys.exit("bench: the MPI runs' numbers differ from the reference's")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
