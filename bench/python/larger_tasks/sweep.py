#!/usr/bin/env python3
"""Runs every method on every environment and seed with one step budget per environment; writes
results.json (one record per run) into --out.

    nice -n 10 python bench/python/larger_tasks/sweep.py --out OUT [--jobs 2] [--seeds 1 2 3]
        [--methods anv1 anv1_adaptive anv2 batchu cma pygad] [--envs Acrobot-v1 Hopper-v5]
        [--budget Acrobot-v1=STEPS Hopper-v5=STEPS] [--episodes Acrobot-v1=100 Hopper-v5=20]

--methods and --envs (alias --tasks) pick a part of the grid (default: all of it); --budget overrides
the default budget of the environments it names.

A run's record: the best return per generation, the steps used after each, the final policy's mean
return over fresh episodes, the steps used in all, its wall and CPU seconds, and the versions. Runs go
to --jobs worker processes, longest first; each worker runs one run at a time on one thread. Each
finished run is written at once to OUT/runs/; a run whose file is there already is not run again, so
an interrupted sweep resumes, and results.json gathers every run file in OUT/runs.
"""
from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

# The sweep's default budgets (environment steps per training run) and final-score episodes; chosen,
# before anv2 was added, so that 5 methods x 2 environments x 3 seeds take about an hour on 2 cores
# (README.md says how).
DEFAULT_BUDGET = {"Acrobot-v1": 400_000, "Hopper-v5": 800_000}
DEFAULT_EPISODES = {"Acrobot-v1": 100, "Hopper-v5": 20}


def run_one(method: str, env_id: str, seed: int, budget: int, episodes: int) -> dict:
    """One training run and its final score, timed."""
    import methods
    from task import StepBudget, Task

    wall0, cpu0 = time.perf_counter(), time.process_time()
    task = Task(env_id, recurrent=methods.is_recurrent(method))
    steps = StepBudget(budget)
    rec = methods.run(method, task, steps, seed)
    train_wall = time.perf_counter() - wall0
    mean, std = task.score(rec["final_genome"], seed, episodes)
    task.close()
    rec.update({"method": method, "env": env_id, "seed": seed, "budget": budget, "steps_used": steps.used,
                "final_return": mean, "final_return_std": std, "final_episodes": episodes,
                "train_wall_seconds": train_wall, "wall_seconds": time.perf_counter() - wall0,
                "cpu_seconds": time.process_time() - cpu0, "num_params": task.num_params,
                "versions": methods.versions()})
    return rec


def _pairs(items: list[str], what: str) -> dict[str, int]:
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep:
            raise SystemExit(f"--{what} takes ENV=NUMBER, got {item!r}")
        out[key] = int(value)
    return out


def main(argv=None) -> int:
    import methods

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--methods", nargs="+", default=list(methods.NAMES), choices=methods.NAMES)
    p.add_argument("--envs", "--tasks", nargs="+", default=list(DEFAULT_BUDGET), dest="envs",
                   help="gymnasium ids (default: %(default)s); another id needs --budget and --episodes")
    p.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    p.add_argument("--budget", nargs="+", default=[], help="ENV=STEPS, overriding the default budget")
    p.add_argument("--episodes", nargs="+", default=[], help="ENV=N, fresh episodes for the final score")
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args(argv)
    budget = {**DEFAULT_BUDGET, **_pairs(a.budget, "budget")}
    episodes = {**DEFAULT_EPISODES, **_pairs(a.episodes, "episodes")}
    for env in a.envs:
        if env not in budget or env not in episodes:
            raise SystemExit(f"no budget or episode count for {env}: pass --budget {env}=N --episodes {env}=N")

    # Longest first, so that the last runs to finish are short ones (MuJoCo steps cost more).
    grid = [(m, e, s) for e in sorted(a.envs, key=lambda e: -budget[e]) for m in a.methods for s in a.seeds]
    run_dir = a.out / "runs"
    run_dir.mkdir(parents=True, exist_ok=True)
    gathered_runs(run_dir, budget)  # before spending any time
    todo = [(m, e, s) for m, e, s in grid if not run_file(run_dir, m, e, s).exists()]
    wall0 = time.perf_counter()
    finished = 0

    def keep(r: dict) -> None:
        nonlocal finished
        run_file(run_dir, r["method"], r["env"], r["seed"]).write_text(json.dumps(r) + "\n")
        finished += 1
        print(f"[{finished}/{len(todo)}] {r['method']} {r['env']} seed {r['seed']}: final {r['final_return']:.1f}, "
              f"{r['generations']} generations, {r['wall_seconds']:.0f} s", file=sys.stderr, flush=True)

    if a.jobs <= 1:
        for m, e, s in todo:
            keep(run_one(m, e, s, budget[e], episodes[e]))
    else:
        with ProcessPoolExecutor(max_workers=a.jobs) as pool:
            for f in [pool.submit(run_one, m, e, s, budget[e], episodes[e]) for m, e, s in todo]:
                keep(f.result())
    wall = time.perf_counter() - wall0
    # The workers have exited here, so RUSAGE_CHILDREN holds all of their CPU time (pool overhead too).
    used = [resource.getrusage(who) for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)]
    invocation = {"command": " ".join(["sweep.py"] + (argv if argv is not None else sys.argv[1:])),
                  "runs": len(todo), "jobs": a.jobs, "wall_seconds": wall,
                  "process_cpu_seconds": sum(u.ru_utime + u.ru_stime for u in used)}
    write_results(a.out, budget, episodes, invocation)
    print(f"{len(todo)} runs in {wall:.0f} s wall -> {a.out / 'results.json'}", file=sys.stderr)
    return 0


def run_file(run_dir: Path, method: str, env: str, seed: int) -> Path:
    return run_dir / f"{env}__{method}__seed{seed}.json"


def gathered_runs(run_dir: Path, budget: dict) -> list[dict]:
    """Every run file in run_dir; each must have this invocation's budget for its environment, since
    an earlier invocation's run with another budget would not compare with this one's."""
    runs = [json.loads(p.read_text()) for p in sorted(run_dir.glob("*.json"))]
    for r in runs:
        if r["budget"] != budget.get(r["env"]):
            raise SystemExit(f"{run_dir} holds a {r['env']} run with budget {r['budget']}, not "
                             f"{budget.get(r['env'])}: use another --out or the same --budget")
    return runs


def write_results(out: Path, budget: dict, episodes: dict, invocation: dict) -> None:
    """results.json from every run file in out/runs (this invocation's and earlier ones'), with the
    history of the invocations that made them, so that a sweep can be resumed or completed in parts."""
    import methods

    old = out / "results.json"
    invocations = json.loads(old.read_text())["invocations"] if old.exists() else []
    invocations.append(invocation)
    runs = gathered_runs(out / "runs", budget)
    envs = sorted({r["env"] for r in runs}, key=lambda e: -budget.get(e, 0))
    order = {m: i for i, m in enumerate(methods.NAMES)}
    results = {"budget": {e: budget[e] for e in envs}, "final_episodes": {e: episodes[e] for e in envs},
               "methods": sorted({r["method"] for r in runs}, key=order.get), "envs": envs,
               "seeds": sorted({r["seed"] for r in runs}),
               "wall_seconds": sum(i["wall_seconds"] for i in invocations),
               "cpu_seconds": sum(r["cpu_seconds"] for r in runs),
               "invocations": invocations, "versions": methods.versions(), "runs": runs}
    old.write_text(json.dumps(results, indent=1) + "\n")


if __name__ == "__main__":
    sys.exit(main())
