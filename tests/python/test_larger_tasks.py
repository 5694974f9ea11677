"""A small smoke of bench/python/larger_tasks (issue 17 part 3): every method (anv2 included) on Acrobot-v1
and Hopper-v5 with a tiny step budget and one seed, and a part of the grid picked by --methods, --tasks
and --budget. Checks the results.json keys, that every return is finite, and that no run spent more
environment steps than its budget. cma, pygad and gymnasium's mujoco extra come with
tools/setup-python.sh, so they are required here, not skipped."""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "bench" / "python" / "larger_tasks"
sys.path.insert(0, str(BENCH))

import methods  # noqa: E402
import sweep  # noqa: E402

# Acrobot: one generation of 50 episodes that time out costs 25,000 steps, so 26,000 gives the
# population-50 methods one generation and a cut-short second. Hopper's falling starts are short.
BUDGET = {"Acrobot-v1": 26_000, "Hopper-v5": 4_000}
OBSERVATIONS = {"Acrobot-v1": 6, "Hopper-v5": 11}
RUN_KEYS = {"method", "env", "seed", "budget", "steps_used", "best_per_generation", "steps_per_generation",
            "generations", "population", "final_return", "final_return_std", "final_episodes",
            "final_genome", "num_params", "wall_seconds", "train_wall_seconds", "cpu_seconds", "versions"}


def test_the_sweep_s_json_on_a_tiny_budget(tmp_path):
    args = ["--out", str(tmp_path), "--seeds", "1", "--jobs", "1",
            "--budget", *(f"{e}={b}" for e, b in BUDGET.items()),
            "--episodes", "Acrobot-v1=3", "Hopper-v5=2"]
    assert sweep.main(args) == 0
    data = json.loads((tmp_path / "results.json").read_text())
    for key in ("budget", "final_episodes", "methods", "envs", "seeds", "wall_seconds", "cpu_seconds",
                "invocations", "versions", "runs"):
        assert key in data
    assert data["budget"] == BUDGET and len(data["invocations"]) == 1
    for peer in ("anv1", "cma", "pygad", "gymnasium", "mujoco", "numpy"):
        assert data["versions"][peer]
    assert {(r["method"], r["env"]) for r in data["runs"]} == {(m, e) for m in methods.NAMES for e in BUDGET}
    for r in data["runs"]:
        what = f"{r['method']} on {r['env']}"
        assert RUN_KEYS <= set(r), what
        assert r["budget"] == BUDGET[r["env"]]
        assert 0 < r["steps_used"] <= r["budget"], what
        assert r["generations"] == len(r["best_per_generation"]) == len(r["steps_per_generation"]) >= 1, what
        steps = r["steps_per_generation"]
        assert steps == sorted(steps) and steps[-1] <= r["steps_used"], what
        assert all(math.isfinite(v) for v in r["best_per_generation"]), what
        assert math.isfinite(r["final_return"]) and math.isfinite(r["final_return_std"]), what
        assert len(r["final_genome"]) == r["num_params"], what
        if r["env"] == "Acrobot-v1":
            assert -500 <= r["final_return"] <= 0, what  # -1 per step, 500 steps at most
        if r["method"] == "anv2_recurrent":
            # The Elman net: W_0 reads the 16 fed-back hidden values too.
            obs, outs = OBSERVATIONS[r["env"]], {"Acrobot-v1": 3, "Hopper-v5": 3}[r["env"]]
            assert r["num_params"] == 16 * (obs + 16 + 1) + outs * 17, what
        if r["method"] in ("anv2", "anv2_recurrent"):
            # The library's defaults at population 50, with probes drawn from the seed (32 x observations).
            assert r["population"] == 50 and r["anv2_config"]["population"] == 50, what
            assert r["anv2_config"]["probes_shape"] == [32, OBSERVATIONS[r["env"]]], what
            assert r["changes"] >= 0 and r["stagnations"] >= 0 and math.isfinite(r["final_magnitude"]), what


def test_methods_tasks_and_budget_pick_a_part_of_the_grid(tmp_path):
    args = ["--out", str(tmp_path), "--methods", "anv2", "--tasks", "Hopper-v5", "--seeds", "2",
            "--jobs", "1", "--budget", "Hopper-v5=3000", "--episodes", "Hopper-v5=1"]
    assert sweep.main(args) == 0
    data = json.loads((tmp_path / "results.json").read_text())
    assert data["methods"] == ["anv2"] and data["envs"] == ["Hopper-v5"] and data["seeds"] == [2]
    assert data["budget"] == {"Hopper-v5": 3000}
    [r] = data["runs"]
    assert (r["method"], r["env"], r["seed"], r["budget"]) == ("anv2", "Hopper-v5", 2, 3000)
    assert 0 < r["steps_used"] <= 3000
