#!/usr/bin/env python3
"""`anv1 track` over every motion x speed (0.25, 0.5, 1.0) x seed for several configurations, and the
table that compares them with the rule on the same fresh episodes (docs/tracking.md).

    tools/track_policies.py build/apps/anv1/anv1 runs/track-policies --seeds 1 2 3 --jobs 2 \\
        --config recurrent "--policy recurrent --trials 3" --config feedforward "--policy feedforward --trials 3"

Each run goes to OUT/<config>/<motion>-<speed>-s<seed> with --threads 1 (a folder already holding a
finished run is read, not rerun). The runs of the configurations alternate in the job list, so that
a machine shared by --jobs runs at a time slows each configuration alike. Per cell the table gives the
rule's centred fraction (the same for every configuration: the same check episodes), and per
configuration the champions' mean and per-seed values, the evolution's episodes per run (generations
x population x trials, mean over the seeds) and its wall time per run (mean seconds).
"""
import argparse
import concurrent.futures
import json
import os
import shlex
import sys

from cli_runs import run_once

MOTIONS = ["sweep", "sine", "walk"]
SPEEDS = ["0.25", "0.5", "1.0"]


def folder(out, config, motion, speed, seed):
    return os.path.join(out, config, f"{motion}-{speed}-s{seed}")


def run(anv1, out, config, flags, motion, speed, seed):
    d = folder(out, config, motion, speed, seed)
    run_once([anv1, "track", "--motion", motion, "--speed", speed, "--seed", str(seed), "--threads", "1", "--quiet",
              "--out", d] + shlex.split(flags), d)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("anv1")
    p.add_argument("out")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--config", nargs=2, action="append", metavar=("NAME", "FLAGS"), required=True)
    p.add_argument("--table-only", action="store_true", help="print the table of the runs already there")
    a = p.parse_args()
    jobs = [(name, flags, m, s, seed) for m in MOTIONS for s in SPEEDS for seed in a.seeds for name, flags in a.config]
    if not a.table_only:
        with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
            for f in [pool.submit(run, a.anv1, a.out, *j) for j in jobs]:
                f.result()
    names = [n for n, _ in a.config]
    head = "| motion | speed | rule | " + " | ".join(f"{n} (per seed) | episodes, s" for n in names) + " |"
    print(head)
    print("|" + "---|" * (3 + 2 * len(names)))
    wins = {n: 0 for n in names}
    for m in MOTIONS:
        for s in SPEEDS:
            row = [m, s]
            rule = None
            for n in names:
                runs = [json.load(open(os.path.join(folder(a.out, n, m, s, seed), "summary.json"))) for seed in a.seeds]
                champ = [r["centred_fraction"] for r in runs]
                r_rule = sum(r["reference_centred_fraction"]["rule"] for r in runs) / len(runs)
                rule = r_rule if rule is None else rule
                mean = sum(champ) / len(champ)
                wins[n] += mean >= r_rule - 1e-9  # a tie (the same centred steps) counts
                episodes = sum(r["generations"] * r["population"] * r["trials"] for r in runs) / len(runs)
                secs = sum(r["seconds"] for r in runs) / len(runs)
                row.append(f"{mean:.2f} ({', '.join(f'{c:.2f}' for c in champ)})")
                row.append(f"{episodes:.0f}, {secs:.0f}")
            row.insert(2, f"{rule:.2f}")
            print("| " + " | ".join(row) + " |")
    print()
    for n in names:
        print(f"{n}: champion >= rule in {wins[n]} of {len(MOTIONS) * len(SPEEDS)} cells")


if __name__ == "__main__":
    sys.exit(main())
