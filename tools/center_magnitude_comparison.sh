#!/usr/bin/env bash
# Issue 17 part 2: ANv1 with and without --adaptive-magnitude on 2-DOF centering (LocNet in the loop),
# 30 experiments each: the three kinds of off-centre cell (a corner, top-left; an edge row, top; an edge
# column, left: the other five follow by symmetry) x seeds 101..110, seeds never used to choose anything.
# Prints one TSV row per run, then the summary per variant: converged of 30, median generations to
# convergence among those that converged, and the mean generations with unconverged runs at the cap.
# Usage: tools/center_magnitude_comparison.sh ANV1_BINARY OUT_DIR [extra anv1 center flags...]
set -euo pipefail
anv1=$1
out=$2
shift 2
mkdir -p "$out"
rows="$out/runs.tsv"
printf 'variant\tstart\tseed\tconverged\tgenerations\n' > "$rows"
for variant in constant adaptive; do
  flags=()
  [ "$variant" = adaptive ] && flags=(--adaptive-magnitude)
  for start in top-left top left; do
    for seed in $(seq 101 110); do
      dir="$out/${variant}_${start}_seed$seed"
      rm -rf "$dir"
      "$anv1" center --dof 2 --start "$start" --seed "$seed" --out "$dir" "${flags[@]}" "$@" >/dev/null 2>&1
      python3 -c "import json,sys; s=json.load(open('$dir/summary.json')); print('$variant\t$start\t$seed\t%s\t%d' % (s['converged'], s['generations']))" >> "$rows"
    done
  done
done
cat "$rows"
python3 - "$rows" <<'PY'
import csv, statistics, sys
runs = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
for v in ("constant", "adaptive"):
    r = [x for x in runs if x["variant"] == v]
    conv = [int(x["generations"]) for x in r if x["converged"] == "True"]
    allg = [int(x["generations"]) for x in r]
    med = statistics.median(conv) if conv else float("nan")
    print(f"{v}: converged {len(conv)}/{len(r)}, median generations (converged) {med}, "
          f"mean generations (unconverged at the cap) {statistics.mean(allg):.1f}")
PY
