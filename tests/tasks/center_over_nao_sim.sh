#!/usr/bin/env bash
# End to end: `anv1 center --robot tcp://...` against `anv1 nao sim` (the qi protocol over loopback)
# converges like the in-process simulator, and its closing check centres from the left.
set -euo pipefail
anv1=$1
work=$(mktemp -d)
sim=
trap '[ -n "$sim" ] && kill "$sim" 2>/dev/null; rm -rf "$work"' EXIT
# shellcheck source=nao_sim_helper.sh
source "$(dirname "$0")/nao_sim_helper.sh"

# Bad values: exit 2, the one line naming the user's flag (the library's check, or the command's own for
# values only it takes), nothing written.
refused() {  # refused "MESSAGE" ARGS...
  local want=$1 rc=0
  shift
  "$anv1" center "$@" --out "$work/bad" 2>"$work/err" || rc=$?
  [ $rc -eq 2 ] || { echo "center $*: exit $rc, want 2: $(cat "$work/err")"; exit 1; }
  [ "$(cat "$work/err")" = "anv1: error: $want" ] || { echo "center $*: '$(cat "$work/err")', want '$want'"; exit 1; }
  [ ! -e "$work/bad" ] || { echo "center $*: wrote $work/bad"; exit 1; }
}
refused "--pop must be in 2..1000000, got 1" --pop 1
refused "--hidden must be in 1..1024, got 0" --hidden 0
refused "--episodes must be in 1..1000, got 1001" --episodes 1001
refused "--generations must be >= 1, got 0" --generations 0
refused "--converge-count must be in 1..15, got 16" --converge-count 16
refused "--increment must be in (0, 45] degrees, got 50" --increment 50
refused "--threads must be >= 0, got -1" --threads -1
refused "--robot must be sim, tcp://host:port or tcps://host:port, got 'udp://nao'" --robot udp://nao
refused "--start must be one of left, center, right, top-left, top, top-right, bottom-left, bottom, bottom-right, got 'up'" --start up
refused "--start must be left, center or right with dof 1 (the others need dof 2), got 'top'" --start top
refused "--dof must be in 1..2, got 3" --dof 3
refused "--perception must be one of locnet, oracle, got 'sonar'" --perception sonar
refused "--judge must be one of auto, perceived, truth, effect, got 'maybe'" --judge maybe
refused "--reward must be one of center, left-third, got 'spin'" --reward spin
"$anv1" center --help | grep -F -- "--pop " | grep -qF "must be in 2..1000000" || { echo "--help lacks --pop's range"; exit 1; }

# The enums go to config.json by name and come back on --resume: a run stopped after 2 generations
# and continued to 4 (config.json's limit raised, as a longer run's would be) is the 4-generation run.
common=(--start right --perception oracle --judge perceived --reward left-third --seed 4 --converge-count 15 --threads 2)
"$anv1" center "${common[@]}" --generations 4 --out "$work/whole" >/dev/null
"$anv1" center "${common[@]}" --generations 2 --out "$work/part" >/dev/null
python3 - "$work/part/config.json" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))
want = {"dof": 1, "start": "right", "perception": "oracle", "judge": "perceived", "reward": "left-third", "robot": "sim",
        "generations": 2, "converge_count": 15, "pop": 15, "seed": 4, "command": "center"}
assert all(c[k] == v for k, v in want.items()), c
assert set(c) == set(want) | {"episodes", "hidden", "image_size", "increment_deg", "model", "version",
                                "adaptive_magnitude", "magnitude_min", "magnitude_max", "algo", "anv2_without",
                                "anv2_elite", "anv2_immigrants", "anv2_change_immigrants", "anv2_stagnation",
                                "seeds", "first_seed"}, sorted(c)
c["generations"] = 4
json.dump(c, open(sys.argv[1], "w"), indent=2)
PY
"$anv1" center --resume "$work/part" >/dev/null
diff <(sed 's/,[^,]*$//' "$work/whole/generations.csv") <(sed 's/,[^,]*$//' "$work/part/generations.csv") ||
  { echo "resumed centering run differs from the uninterrupted one"; exit 1; }
cmp -s "$work/whole/champion.genome" "$work/part/champion.genome" || { echo "resumed champion differs"; exit 1; }
start_nao_sim "$anv1" "$work" left
"$anv1" center --robot "$url" --start left --seed 1 --generations 15 --out "$work/run"
grep -q '"converged": true' "$work/run/summary.json" || { echo "did not converge"; cat "$work/run/generations.csv"; exit 1; }
head -1 "$work/run/generations.csv" | grep -q perception_accuracy  # the sim reports ground truth
python3 - "$work/run/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
assert s["generations"] <= 10, s["generations"]
assert s["closing_check"]["left"]["centered"], s["closing_check"]["left"]
print("converged in", s["generations"], "generations over the qi protocol")
PY
# Two degrees of freedom over the same server: HeadPitch goes through ALMotion to the MuJoCo head, whose
# camera follows it; the run ends (converged or at its cap) with a closing check from all nine cells.
"$anv1" center --robot "$url" --dof 2 --start top --seed 1 --generations 8 --out "$work/run2"
python3 - "$work/run2/summary.json" "$work/run2/config.json" <<'PY'
import json, sys
s, c = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
assert c["dof"] == 2 and s["dof"] == 2, (c, s)
assert len(s["closing_check"]) == 9, s["closing_check"].keys()
moved = [v["final_pitch_deg"] for v in s["closing_check"].values() if abs(v["final_pitch_deg"]) > 1]
print("2-DOF over the qi protocol:", "converged" if s["converged"] else "did not converge", "after",
      s["generations"], "generations; closing check centred", sum(v["centered"] for v in s["closing_check"].values()),
      "of 9; pitch moved in", len(moved))
PY
