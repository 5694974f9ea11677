#!/usr/bin/env bash
# End to end: `anv1 center --robot tcp://...` against `anv1 nao sim` (the qi protocol over loopback)
# converges like the in-process simulator, and its closing check centres from the left.
set -euo pipefail
anv1=$1
work=$(mktemp -d)
trap 'kill "$sim" 2>/dev/null || true; rm -rf "$work"' EXIT
"$anv1" nao sim --listen tcp://127.0.0.1:0 --start left --time-scale 20 --duration 240 >"$work/sim.json" 2>"$work/sim.err" &
sim=$!
for _ in $(seq 100); do
  grep -q listening "$work/sim.json" 2>/dev/null && break
  sleep 0.1
done
url=$(sed -n 's/.*"listening":"\([^"]*\)".*/\1/p' "$work/sim.json")
[ -n "$url" ] || { echo "nao sim did not start: $(cat "$work/sim.err")"; exit 1; }
"$anv1" center --robot "$url" --start left --seed 1 --max-generations 15 --out "$work/run"
grep -q '"converged": true' "$work/run/summary.json" || { echo "did not converge"; cat "$work/run/generations.csv"; exit 1; }
head -1 "$work/run/generations.csv" | grep -q perception_accuracy  # the sim reports ground truth
python3 - "$work/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["generations"] <= 10, s["generations"]
assert s["closing_check"]["left"]["centered"], s["closing_check"]["left"]
print("converged in", s["generations"], "generations over the qi protocol")
PY
