#!/usr/bin/env bash
# Issue 15 part 1: `anv1 center --dof 2` from each of the 9 start cells x 3 seeds, LocNet in the loop
# (the default perception), the default settings otherwise. Prints one TSV row per run:
# start, seed, converged, generations, champion best, mean perception accuracy, closing-check cells centred.
# Usage: tools/center_dof2_results.sh ANV1_BINARY OUT_DIR [extra anv1 center flags...]
set -euo pipefail
anv1=$1
out=$2
shift 2
mkdir -p "$out"
printf 'start\tseed\tconverged\tgenerations\tbest\tperception_accuracy\tcentred_of_9\n'
for start in top-left top top-right left center right bottom-left bottom bottom-right; do
  for seed in 1 2 3; do
    dir="$out/${start}_seed$seed"
    rm -rf "$dir"
    "$anv1" center --dof 2 --start "$start" --seed "$seed" --out "$dir" "$@" >/dev/null
    python3 - "$dir" "$start" "$seed" <<'PY'
import csv, json, sys
d, start, seed = sys.argv[1:]
s = json.load(open(d + "/summary.json"))
rows = list(csv.DictReader(open(d + "/generations.csv")))
acc = [float(r["perception_accuracy"]) for r in rows if r.get("perception_accuracy")]
centred = sum(1 for v in s["closing_check"].values() if v["centered"])
print(f'{start}\t{seed}\t{s["converged"]}\t{s["generations"]}\t{float(rows[-1]["best"]):.0f}\t'
      f'{sum(acc) / len(acc):.3f}\t{centred}')
PY
  done
done
