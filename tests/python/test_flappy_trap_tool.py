"""bench/flappy_trap/trap.py (docs/flappy_trap.md's experiments) on a tiny case: it runs, its numpy copy
of the policy flies as the library does, and its shares are shares."""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "bench" / "flappy_trap" / "trap.py"


def load_trap():
    spec = importlib.util.spec_from_file_location("flappy_trap", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_trap_tool_runs_and_its_policy_is_the_librarys(tmp_path, capsys):
    trap = load_trap()
    out = tmp_path / "trap.json"
    args = ["--seeds", "1001-1002", "--generations", "3", "--snapshots", "0,2", "--fresh", "2",
            "--saturation-games", "1", "--max-frames", "400", "--out", str(out)]
    trap.main(args)
    result = json.loads(out.read_text())
    assert [r["seed"] for r in result["runs"]] == [1001, 1002]
    for run in result["runs"]:
        assert len(run["best_pipes"]) == 3 and len(run["first_gap_tops"]) == 3
        assert all(80 <= t <= 221 for t in run["first_gap_tops"])
        assert set(run["snapshots"]) == {"0", "2"}
        for snap in run["snapshots"].values():
            assert snap["numpy_policy_matches_library"]
            for key in ("saturated_share", "always_saturated_unit_share", "winner_top_share"):
                assert 0.0 <= snap[key] <= 1.0, key
            assert 1 <= snap["winner_rank_median"] <= 50
    # U(+-30) saturates the hidden units, U(+-1) does not (docs/flappy_trap.md (b)).
    init = result["generation0_saturated_share_by_init_scale"]
    assert init["30.0"] > 0.5 > init["1.0"]
    first = capsys.readouterr().out
    trap.main(["--summarise-only", "--out", str(out)])  # the saved result prints the same numbers
    assert capsys.readouterr().out == first
