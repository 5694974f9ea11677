#!/usr/bin/env bash
# Issue 15 part 2: `anv1 track` for each motion x speed (0.25, 0.5, 1.0) x seeds, LocNet in the loop
# (the default perception), the default settings otherwise (pop 15, 30 steps, at most 30 generations,
# 20 fresh check episodes). Runs into OUT_DIR/<motion>-<speed>-s<seed> (a folder already holding a
# finished run is read, not rerun), then prints docs/tracking.md's table: per motion and speed, the mean
# over the seeds of the champion's, the rule's and chance's centred fraction on the same fresh episodes.
# Usage: tools/track_results.sh ANV1_BINARY OUT_DIR "SEEDS" [extra anv1 track flags...]
set -euo pipefail
anv1=$1
out=$2
seeds=$3
shift 3
mkdir -p "$out"
for m in sweep sine walk; do
  for s in 0.25 0.5 1.0; do
    for seed in $seeds; do
      dir="$out/$m-$s-s$seed"
      [ -f "$dir/summary.json" ] && continue
      rm -rf "$dir"
      "$anv1" track --motion "$m" --speed "$s" --seed "$seed" --out "$dir" "$@" >/dev/null 2>&1
    done
  done
done
python3 - "$out" "$seeds" <<'PY'
import json, sys
out, seeds = sys.argv[1], sys.argv[2].split()
print("| motion | speed | champion | rule | random | converged | champion per seed |")
print("|---|---|---|---|---|---|---|")
for m in ["sweep", "sine", "walk"]:
    for s in ["0.25", "0.5", "1.0"]:
        runs = [json.load(open(f"{out}/{m}-{s}-s{seed}/summary.json")) for seed in seeds]
        mean = lambda xs: sum(xs) / len(xs)
        champ = [r["centred_fraction"] for r in runs]
        rule = mean([r["reference_centred_fraction"]["rule"] for r in runs])
        rnd = mean([r["reference_centred_fraction"]["random"] for r in runs])
        conv = sum(r["converged"] for r in runs)
        print(f"| {m} | {s} | {mean(champ):.2f} | {rule:.2f} | {rnd:.2f} | {conv}/{len(runs)} | "
              + ", ".join(f"{c:.2f}" for c in champ) + " |")
PY
