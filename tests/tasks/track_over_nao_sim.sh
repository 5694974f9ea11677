#!/usr/bin/env bash
# End to end: `anv1 track --robot tcp://...` against `anv1 nao sim`: the object moves over the qi
# protocol (ANV1Simulation.setObjectAzimuth), LocNet sees the frames ALVideoDevice serves, and the run
# folder and summary are those of the in-process simulator.
set -euo pipefail
anv1=$1
work=$(mktemp -d)
sim=
trap '[ -n "$sim" ] && kill "$sim" 2>/dev/null; rm -rf "$work"' EXIT
# shellcheck source=nao_sim_helper.sh
source "$(dirname "$0")/nao_sim_helper.sh"
start_nao_sim "$anv1" "$work" center
"$anv1" track --robot "$url" --motion sweep --speed 0.5 --seed 1 --pop 4 --converge-count 4 --steps 10 \
  --generations 2 --check-episodes 4 --trials 1 --out "$work/run"
python3 - "$work/run/summary.json" "$work/run/generations.csv" "$url" <<'PY'
import csv, json, sys
s = json.load(open(sys.argv[1]))
assert s["robot"] == sys.argv[3] and s["generations"] == 2 and s["threads"] == 1, s
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 2 and all(float(r["perception_accuracy"]) > 0.5 for r in rows), rows
rule, rnd = s["reference_centred_fraction"]["rule"], s["reference_centred_fraction"]["random"]
# The object moved (a still one, centred at the start, the rule would keep centred every step), and
# the rule, seeing it through LocNet, follows it better than chance.
assert rnd < rule < 1.0, s["reference_centred_fraction"]
print("track over the qi protocol: champion %.3f, rule %.3f, random %.3f" % (s["centred_fraction"], rule, rnd))
PY
