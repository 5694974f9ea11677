#!/usr/bin/env python3
"""ANv1 on gymnasium's CartPole-v1 through the Python API: a 4-16-2 tanh MLP policy (argmax of two
outputs), one episode per individual per generation, every individual on the same
episode seed. Stops when the generation's Winner averages >= 475 over 10 fresh episodes.

    python examples/cartpole.py --seed 1
"""
import argparse

import gymnasium as gym
import numpy as np

import anv1


def episodes(genomes, net, seeds):
    """Return of each genome (row) on each episode seed, all carts stepped together; and the env steps."""
    envs = [gym.make("CartPole-v1") for _ in range(len(genomes) * len(seeds))]
    rows = np.repeat(np.arange(len(genomes)), len(seeds))
    obs = np.array([env.reset(seed=int(s))[0] for env, s in zip(envs, np.tile(seeds, len(genomes)))])
    returns, alive, steps = np.zeros(len(envs)), np.ones(len(envs), bool), 0
    while alive.any():
        live = np.flatnonzero(alive)
        actions = net.forward_population(genomes[rows[live]], obs[live]).argmax(axis=1)
        for i, a in zip(live, actions):
            obs[i], r, terminated, truncated, _ = envs[i].step(int(a))
            returns[i] += r
            steps += 1
            alive[i] = not (terminated or truncated)
    return returns.reshape(len(genomes), len(seeds)).mean(axis=1), steps


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--generations", "--max-generations", dest="generations", type=int, default=100,
                    help="give up after this many generations (--max-generations: the old name)")
    a = ap.parse_args()
    shape = anv1.MlpShape([4, 16, 2], hidden="tanh", output="linear")
    net, es = anv1.Mlp(shape), anv1.Anv1Strategy(shape, a.seed, population=50)
    rng, total = np.random.default_rng(a.seed), 0
    for g in range(a.generations):
        fitness, steps = episodes(es.ask(), net, rng.integers(2**31, size=1))
        es.tell(fitness)
        check, check_steps = episodes(es.best.genome[None, :], net, rng.integers(2**31, size=10))
        total += steps + check_steps
        print(f"generation {g}: best {es.best.fitness:.0f}, mean {fitness.mean():.1f}, "
              f"Winner over 10 fresh episodes {check[0]:.1f}, env steps {total}")
        if check[0] >= 475:
            print(f"solved: seed {a.seed}, generations {g + 1}, env steps {total}")
            return 0
    print(f"not solved in {a.generations} generations, env steps {total}")
    return 1


if __name__ == "__main__":
    raise SystemExit(main())
