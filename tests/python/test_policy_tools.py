"""tools/track_policies.py and tools/flappy_policies.py (the measurements of docs/tracking.md and
docs/flappy.md) on tiny runs: every cell is run once, the tables count what the summaries hold, and a
second call reads the finished runs instead of running them again."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

TOOLS = Path(__file__).resolve().parents[2] / "tools"


def tool(name, *args):
    return subprocess.run([sys.executable, str(TOOLS / name), *args], check=True, capture_output=True, text=True).stdout


def test_track_policies_runs_every_cell_once_and_tables_them(cli, tmp_path):
    flags = "--perception oracle --pop 4 --converge-count 2 --generations 1 --trials 1 --check-episodes 2"
    args = [cli, str(tmp_path), "--seeds", "1", "--jobs", "2", "--config", "ff", flags,
            "--config", "rec", flags + " --policy recurrent"]
    table = tool("track_policies.py", *args)
    rows = [line for line in table.splitlines() if line.startswith("| sweep") or line.startswith("| sine")
            or line.startswith("| walk")]
    assert len(rows) == 9
    # 1 generation x 4 individuals x 1 trial per run, for both configurations.
    assert all(row.count("| 4, ") == 2 for row in rows), table
    assert "ff: champion >= rule in" in table and "rec: champion >= rule in" in table
    assert len(list(tmp_path.glob("*/*/summary.json"))) == 18
    stamps = {p: p.stat().st_mtime_ns for p in tmp_path.glob("*/*/summary.json")}
    assert tool("track_policies.py", *args) == table  # read back, not rerun
    assert stamps == {p: p.stat().st_mtime_ns for p in tmp_path.glob("*/*/summary.json")}


def test_flappy_policies_tables_every_algorithm_and_net(cli, tmp_path):
    table = tool("flappy_policies.py", cli, str(tmp_path), "--seeds", "2", "--generations", "2", "--jobs", "2")
    lines = table.splitlines()
    assert [line.split(" | ")[:2] for line in lines[2:]] == [
        ["| anv1", "feedforward"], ["| anv1", "recurrent"], ["| anv2", "feedforward"], ["| anv2", "recurrent"]]
    assert all(" of 2 | " in line for line in lines[2:])
    assert len(list(tmp_path.glob("*/s*/summary.json"))) == 8
