#!/usr/bin/env bash
# End to end: `anv1 track` on the in-process simulator with LocNet in the loop, small: the run folder
# holds what center's does, and summary.json compares the champion with the rule and chance on the
# same fresh episodes.
set -euo pipefail
anv1=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$anv1" track --motion sine --speed 0.5 --seed 2 --pop 6 --converge-count 6 --generations 3 --check-episodes 3 --trials 1 --threads 2 \
  --out "$work/run" >"$work/out" 2>"$work/err"
# The outcome in words on stderr; stdout is summary.json's content on one line.
grep -q "centred fraction: champion" "$work/err" || { echo "no result line: $(cat "$work/err")"; exit 1; }
python3 -c 'import json, sys; assert json.load(open(sys.argv[1])) == json.load(open(sys.argv[2]))' \
  "$work/out" "$work/run/summary.json" || { echo "stdout is not summary.json"; exit 1; }
[ "$(wc -l <"$work/out")" -eq 1 ] || { echo "stdout is not one line"; exit 1; }
for f in config.json generations.csv checkpoint.bin champion.genome summary.json learning_curve.png; do
  [ -s "$work/run/$f" ] || { echo "run folder lacks $f"; exit 1; }
done
head -1 "$work/run/generations.csv" | grep -q "at_goal,perception_accuracy" || { echo "generations.csv columns"; exit 1; }
python3 - "$work/run/summary.json" "$work/run/generations.csv" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1]))
assert s["perception"] == "locnet" and s["motion"] == "sine" and s["speed"] == 0.5, s
assert s["network"] == "13-10-3 tanh/linear", s["network"]
fr = [s["centred_fraction"], s["reference_centred_fraction"]["rule"], s["reference_centred_fraction"]["random"]]
assert all(0 <= f <= 1 for f in fr), fr
# LocNet sees the object: perception is far better than chance (1 in 10) on every generation.
acc = [float(r["perception_accuracy"]) for r in csv.DictReader(open(sys.argv[2]))]
assert len(acc) == s["generations"] and min(acc) > 0.5, acc
print("track with LocNet: champion %.3f, rule %.3f, random %.3f; perception accuracy %.2f" % (*fr, min(acc)))
PY
