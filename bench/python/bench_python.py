#!/usr/bin/env python3
"""The Python API's cost against the C++ it wraps, both measured in this run. Prints JSON (or --out FILE).

- ask + tell per generation, population 50 x 251 parameters (ANv1 and the baseline on a 3-50-1 net,
  the library's default settings, fitness U(0, 1000) from Rng(1)): the loop of bench/evolve in Python,
  against bench_evolve's own number.
- anv1.flappy.evaluate bird-frames/s on one thread, against bench/flappy_throughput's policy_1_thread:
  the same 50 birds (flappy_throughput --write-population), the same games (seed 7, generations 0..15,
  4000-frame cap). The machine is shared, so the two alternate in rounds and the medians are compared.

    python bench/python/bench_python.py --bench-dir build/bench [--seconds 2] [--out FILE]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import anv1


def best_of(repeats: int, iters: int, f) -> float:
    """Microseconds per call of f, the best of `repeats` runs of `iters` calls (bench_evolve's rule)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(iters):
            f()
        best = min(best, (time.perf_counter() - t0) * 1e6 / iters)
    return best


def ask_tell(bench_dir: Path, rounds: int) -> dict:
    shape = anv1.MlpShape([3, 50, 1])
    r = anv1.Rng(1)
    fitness = np.array([r.uniform(0, 1000) for _ in range(50)])
    strategies = {"anv1": anv1.Anv1Strategy(shape, 1), "batchu": anv1.BatchuStrategy(shape, 1)}
    py = {name: [] for name in strategies}
    cxx = {name: [] for name in strategies}
    reference = None
    for _ in range(rounds):  # alternating with the C++ bench, so that a change of load hits both
        j = json.loads(subprocess.run([str(bench_dir / "evolve" / "bench_evolve")], check=True, capture_output=True,
                                      text=True).stdout)
        reference = j["reference"]
        for name, strategy in strategies.items():
            def step():
                strategy.ask()
                strategy.tell(fitness)
            py[name].append(best_of(5, 200, step))
            cxx[name].append(j[f"{name}_ask_tell_us"])
    out = {"population": 50, "parameters": shape.num_params, "rounds": rounds,
           "note": "microseconds per generation (ask + tell), best of 5 x 200 per round; medians over rounds",
           "cxx_reference": reference}
    for name in strategies:
        out[name] = {"python_us": statistics.median(py[name]), "cxx_us": statistics.median(cxx[name]),
                     "python_overhead_us": statistics.median(p - c for p, c in zip(py[name], cxx[name])),
                     "python_to_cxx_time": statistics.median(p / c for p, c in zip(py[name], cxx[name])),
                     "python_rounds_us": py[name], "cxx_rounds_us": cxx[name]}
    return out


def flappy(bench_dir: Path, seconds: float, rounds: int) -> dict:
    exe = bench_dir / "flappy_throughput" / "flappy_throughput"
    shape = anv1.MlpShape([3, 50, 1])
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "population.f32"
        subprocess.run([str(exe), "--write-population", str(path)], check=True)
        population = np.fromfile(path, dtype=np.float32).reshape(50, shape.num_params)
    generation = 0

    def python_rate(budget: float) -> float:
        nonlocal generation
        bird_frames, secs = 0, 0.0
        while secs < budget:
            t0 = time.perf_counter()
            r = anv1.flappy.evaluate(population, shape, 7, generation % 16, max_frames=4000, details=True)
            secs += time.perf_counter() - t0
            bird_frames += r.bird_frames
            generation += 1
        return bird_frames / secs

    py, cxx = [], []
    for _ in range(rounds):
        # flappy_throughput spends `seconds` on each of its three measurements; its 1-thread share is a third.
        j = json.loads(subprocess.run([str(exe), str(seconds)], check=True, capture_output=True, text=True).stdout)
        cxx.append(j["policy_1_thread"]["bird_frames_per_s"])
        py.append(python_rate(seconds))
    ratios = [p / c for p, c in zip(py, cxx)]
    return {"population": 50, "policy": shape.describe(), "max_frames": 4000, "rounds": rounds,
            "python_bird_frames_per_s": statistics.median(py), "cxx_bird_frames_per_s": statistics.median(cxx),
            "python_rounds": py, "cxx_rounds": cxx, "ratio_python_to_cxx": statistics.median(ratios),
            "target_ratio": 0.8, "target_met": statistics.median(ratios) >= 0.8}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench-dir", default="build/bench", help="the build's bench/ (bench_evolve, flappy_throughput)")
    ap.add_argument("--seconds", type=float, default=2.0, help="seconds per measurement and round")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--out", help="write the JSON here instead of stdout")
    a = ap.parse_args()
    bench_dir = Path(a.bench_dir)
    result = {"benchmark": "python_api", "anv1_version": anv1.__version__, "python": sys.version.split()[0],
              "ask_tell": ask_tell(bench_dir, a.rounds), "flappy_evaluate_1_thread": flappy(bench_dir, a.seconds, a.rounds)}
    load = os.getloadavg()
    result["load_average_1_5_15_min"] = list(load)
    text = json.dumps(result, indent=2)
    if a.out:
        Path(a.out).write_text(text + "\n")
    else:
        print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
