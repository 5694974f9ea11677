"""Why Flappy runs stay trapped at the first pipes: the experiments of docs/flappy_trap.md.

    .venv/bin/python bench/flappy_trap/trap.py --seeds 1001-1030 --out /tmp/trap.json

Runs ANv1 (the CLI's preset, as `anv1 flappy train --seed S`) on each seed, keeps the population of a few
generations, and measures on them:
  (a) the spread a new pipe sequence causes: the population re-flown on K fresh sequences;
  (b) saturation of the sigmoid hidden units over the observations the birds see;
  (c) the first gap's position: passing the first pipe against the first gap's top;
  (d) the rank of the generation's Winner on the fresh sequences.
A run "learns" when its best bird passes >= 50 pipes in some generation (compare's capable_fraction["50"]).
Everything is seeded: the same command prints the same numbers.
"""
from __future__ import annotations

import argparse
import json
import sys

import numpy as np

import anv1
from anv1._flappy import FlappyGame

CAPABLE = 50
FRESH_BASE = 7_000_000  # run seeds of the fresh sequences: FRESH_BASE + k, generation 0 (no run uses them)


def seed_range(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def fresh_pipe_seed(k: int) -> int:
    return anv1.flappy.pipe_seed(FRESH_BASE + k, 0)


def first_gap_top(pipe_seed: int) -> int:
    return int(FlappyGame.pipe_gaps(pipe_seed, 1)[0])


def hidden_preactivations(pop: np.ndarray, hidden: int, obs: np.ndarray) -> np.ndarray:
    """z = W0 x + b0 for each bird's own observation: (birds, hidden). Genome layout: W0 column-major
    (hidden x 3), then b0 (include/anv1/evolve/mlp.hpp)."""
    w0 = pop[:, : 3 * hidden].reshape(-1, 3, hidden)  # [bird, input j, unit i] = W0[i, j]
    b0 = pop[:, 3 * hidden : 4 * hidden]
    return np.einsum("bj,bji->bi", obs, w0) + b0


def policy_flaps(pop: np.ndarray, hidden: int, obs: np.ndarray) -> np.ndarray:
    h = 1.0 / (1.0 + np.exp(-hidden_preactivations(pop, hidden, obs)))
    w1 = pop[:, 4 * hidden : 5 * hidden]
    b1 = pop[:, 5 * hidden]
    y = 1.0 / (1.0 + np.exp(-(np.sum(w1 * h, axis=1) + b1)))
    return (y <= 0.5).astype(np.uint8)  # the baseline flaps on <= 0.5


def play_saturation(pop: np.ndarray, hidden: int, pipe_seed: int, max_frames: int, limit: float):
    """Flies `pop` on one sequence with a numpy copy of the policy; returns (fitness, |z| > limit count,
    z count, per-unit saturated-on-every-observation count summed over birds)."""
    pop = pop.astype(np.float64)
    game = FlappyGame(len(pop), pipe_seed, max_frames)
    sat = total = 0
    always = np.ones((len(pop), hidden), dtype=bool)
    while not game.done:
        obs = game.observe().astype(np.float64)
        alive = game.alive_mask().astype(bool)
        z = hidden_preactivations(pop, hidden, obs)
        big = np.abs(z) > limit
        sat += int(big[alive].sum())
        total += int(alive.sum()) * hidden
        always &= big | ~alive[:, None]
        game.step(policy_flaps(pop, hidden, obs))
    return game.fitness(), sat, total, int(always.sum())


def analyse_population(pop, fit_own, shape, hidden, k_fresh, max_frames):
    results = [anv1.flappy.evaluate(pop, shape, FRESH_BASE + k, 0, max_frames=max_frames, threads=2, details=True)
               for k in range(k_fresh)]
    fresh = np.stack([np.array(r.fitness) for r in results])  # (K, N)
    winner = int(np.argmax(fit_own))
    within = float(np.mean(np.var(fresh, axis=0)))  # per-individual variance over sequences
    between = float(np.var(np.mean(fresh, axis=0)))  # variance of the individuals' means
    ranks = 1 + np.sum(fresh > fresh[:, [winner]], axis=1)  # 1: no one better on that sequence
    own_rank_order = np.argsort(np.argsort(-fit_own))
    fresh_rank_order = np.argsort(np.argsort(-fresh.mean(axis=0)))
    spearman = float(np.corrcoef(own_rank_order, fresh_rank_order)[0, 1]) if np.std(fit_own) > 0 else float("nan")
    return {
        "within_variance_share": within / (within + between) if within + between > 0 else float("nan"),
        "winner_top_share": float(np.mean(ranks == 1)),
        "winner_rank_median": float(np.median(ranks)),
        "winner_own_fitness": float(fit_own[winner]),
        "winner_fresh_fitness_mean": float(fresh[:, winner].mean()),
        "spearman_own_vs_fresh": spearman,
        "fresh_first_gap_tops": [first_gap_top(fresh_pipe_seed(k)) for k in range(k_fresh)],
        "winner_fresh_fitness": fresh[:, winner].tolist(),
        "winner_fresh_pipes": [int(r.pipes[winner]) for r in results],
    }


def run_seed(seed, generations, snapshots, k_fresh, k_sat, max_frames, limit, init_scale, mutation_magnitude):
    s = anv1.flappy.anv1_strategy(seed, init_scale=init_scale, mutation_magnitude=mutation_magnitude)
    shape, hidden = s.shape, anv1.flappy.ANV1_HIDDEN
    best_pipes, gap_tops, snaps = [], [], {}
    for g in range(generations):
        pop = s.ask()
        r = anv1.flappy.evaluate(pop, shape, seed, g, max_frames=max_frames, threads=2, details=True)
        best_pipes.append(int(r.metrics["best_pipes"]))
        gap_tops.append(first_gap_top(anv1.flappy.pipe_seed(seed, g)))
        if g in snapshots:
            snaps[g] = (np.array(pop), np.array(r.fitness))
        s.tell(r.fitness)
    out = {"seed": seed, "best_pipes": best_pipes, "first_gap_tops": gap_tops,
           "learns": max(best_pipes) >= CAPABLE, "snapshots": {}}
    for g, (pop, fit) in snaps.items():
        a = analyse_population(pop, fit, shape, hidden, k_fresh, max_frames)
        sat = total = always = 0
        for k in range(k_sat):
            fitness, s_, t_, a_ = play_saturation(pop, hidden, fresh_pipe_seed(k), max_frames, limit)
            sat, total, always = sat + s_, total + t_, always + a_
            if k == 0:  # the numpy policy must fly as the library's evaluate does
                ref = anv1.flappy.evaluate(pop, shape, FRESH_BASE, 0, max_frames=max_frames)
                a["numpy_policy_matches_library"] = bool(np.array_equal(fitness, ref))
        a["saturated_share"] = sat / total
        a["always_saturated_unit_share"] = always / (len(pop) * hidden * k_sat)
        out["snapshots"][str(g)] = a
    return out


def init_saturation(seed, init_scale, k_sat, max_frames, limit):
    """Generation 0 of ANv1 with initial weights U(+-init_scale): the saturated share and its fitness."""
    pop = np.array(anv1.flappy.anv1_strategy(seed, init_scale=init_scale).ask())
    sat = total = 0
    for k in range(k_sat):
        _, s_, t_, _ = play_saturation(pop, anv1.flappy.ANV1_HIDDEN, fresh_pipe_seed(k), max_frames, limit)
        sat, total = sat + s_, total + t_
    return sat / total


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="1001-1030", help="run seeds, LO-HI")
    p.add_argument("--generations", type=int, default=75)
    p.add_argument("--snapshots", default="0,10,74", help="generations whose population is analysed")
    p.add_argument("--fresh", type=int, default=20, help="fresh pipe sequences for (a) and (d)")
    p.add_argument("--saturation-games", type=int, default=3, help="fresh sequences flown for (b)")
    p.add_argument("--max-frames", type=int, default=anv1.flappy.MAX_FRAMES)
    p.add_argument("--limit", type=float, default=5.0, help="|z| above which a sigmoid unit counts as saturated")
    p.add_argument("--init-scale", type=float, default=anv1.flappy.ANV1_INIT_SCALE,
                   help="ANv1's initial weights U(+-s) (compare's --anv1-init-scale)")
    p.add_argument("--mutation-magnitude", type=float, default=anv1.flappy.ANV1_MUTATION_MAGNITUDE,
                   help="ANv1's mutated weight U(+-m) (compare's --anv1-mutation-magnitude)")
    p.add_argument("--out", required=True, help="JSON file for every number")
    p.add_argument("--summarise-only", action="store_true", help="print the numbers of an existing --out file")
    a = p.parse_args(argv)
    if a.summarise_only:
        with open(a.out) as f:
            summarise(json.load(f))
        return
    snapshots = {int(x) for x in a.snapshots.split(",")}
    runs = []
    for seed in seed_range(a.seeds):
        runs.append(run_seed(seed, a.generations, snapshots, a.fresh, a.saturation_games, a.max_frames, a.limit,
                             a.init_scale, a.mutation_magnitude))
        print(f"seed {seed}: max best pipes {max(runs[-1]['best_pipes'])}", file=sys.stderr)
    init = {str(sc): float(np.mean([init_saturation(sd, sc, a.saturation_games, a.max_frames, a.limit)
                                    for sd in seed_range(a.seeds)[:10]]))
            for sc in (1.0, 3.0, 30.0)}
    result = {"args": vars(a), "runs": runs, "generation0_saturated_share_by_init_scale": init}
    with open(a.out, "w") as f:
        json.dump(result, f)
    summarise(result)


def summarise(result):
    runs = result["runs"]
    learn = [r for r in runs if r["learns"]]
    trap = [r for r in runs if not r["learns"]]
    print(f"runs {len(runs)}: learn (>= {CAPABLE} pipes) {len(learn)}, trapped {len(trap)}")
    print("trapped runs' max best pipes:", sorted(max(r["best_pipes"]) for r in trap))
    for g in sorted({int(g) for r in runs for g in r["snapshots"]}):
        for name, group in (("learn", learn), ("trapped", trap)):
            snaps = [r["snapshots"][str(g)] for r in group if str(g) in r["snapshots"]]
            if not snaps:
                continue
            med = lambda key: float(np.nanmedian([s_[key] for s_ in snaps]))
            print(f"gen {g:>3} {name:>7} (n={len(snaps)}): within-sequence variance share {med('within_variance_share'):.2f}, "
                  f"winner top on fresh {med('winner_top_share'):.2f}, winner rank median {med('winner_rank_median'):.1f}, "
                  f"winner own/fresh fitness {med('winner_own_fitness'):.0f}/{med('winner_fresh_fitness_mean'):.0f}, "
                  f"spearman {med('spearman_own_vs_fresh'):.2f}, saturated |z|>limit {med('saturated_share'):.2f}, "
                  f"units saturated on every observation {med('always_saturated_unit_share'):.2f}, "
                  f"numpy policy = library {all(s_['numpy_policy_matches_library'] for s_ in snaps)}")
    print("generation 0 saturated share by init scale:", result["generation0_saturated_share_by_init_scale"])
    # (c) passing the first pipe (best_pipes >= 1) against the generation's first gap top, every generation.
    bins = [(80, 115), (116, 150), (151, 185), (186, 221)]
    for name, group in (("learn", learn), ("trapped", trap)):
        line = []
        for lo, hi in bins:
            hits = [bp >= 1 for r in group for bp, t in zip(r["best_pipes"], r["first_gap_tops"]) if lo <= t <= hi]
            line.append(f"{lo}-{hi}: {np.mean(hits):.2f} (n={len(hits)})" if hits else f"{lo}-{hi}: -")
        print(f"(c) {name}: share of generations whose best bird passed pipe 1, by first gap top:", ", ".join(line))
    # (c) the last Winner of each trapped run on the fresh sequences: pipes passed against the first gap top.
    last = str(max(int(g) for g in runs[0]["snapshots"]))
    for name, group in (("learn", learn), ("trapped", trap)):
        line = []
        for lo, hi in bins:
            fits = [f for r in group for f, t in zip(r["snapshots"][last]["winner_fresh_pipes"],
                                                      r["snapshots"][last]["fresh_first_gap_tops"]) if lo <= t <= hi]
            line.append(f"{lo}-{hi}: {np.mean([f >= 1 for f in fits]):.2f} (n={len(fits)})" if fits else f"{lo}-{hi}: -")
        print(f"(c) gen {last} Winner of {name} runs, share of fresh sequences where it passed pipe 1:",
              ", ".join(line))
    # (c) the gap a last Winner did not pass: its top's change from the previous gap (px; > 0: lower),
    # against every such change in the same sequences' first 30 pipes.
    for name, group in (("learn", learn), ("trapped", trap)):
        at_death, every = [], []
        for r in group:
            sn = r["snapshots"][last]
            for k, pipes in enumerate(sn["winner_fresh_pipes"]):
                tops = FlappyGame.pipe_gaps(fresh_pipe_seed(k), 31)
                every += [b - a_ for a_, b in zip(tops[:30], tops[1:31])]
                if 1 <= pipes <= 30:
                    at_death.append(tops[pipes] - tops[pipes - 1])
        if at_death:
            at_death, every = np.array(at_death), np.array(every)
            print(f"(c) gen {last} Winner of {name} runs, the gap it did not pass (pipes 2-31, n={len(at_death)}): "
                  f"mean |change| {np.mean(np.abs(at_death)):.0f} px (all pairs {np.mean(np.abs(every)):.0f}), "
                  f"higher than the previous by > 60 px {np.mean(at_death < -60):.2f} (all {np.mean(every < -60):.2f}), "
                  f"lower by > 60 px {np.mean(at_death > 60):.2f} (all {np.mean(every > 60):.2f})")
    # (c) did the learning runs meet easier first gaps early on? First gap tops of generations 0-9.
    for name, group in (("learn", learn), ("trapped", trap)):
        tops = [t for r in group for t in r["first_gap_tops"][:10]]
        if tops:
            print(f"(c) {name}: first gap top, generations 0-9: mean {np.mean(tops):.0f}, sd {np.std(tops):.0f}")


if __name__ == "__main__":
    main()
