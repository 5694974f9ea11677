"""The one policy every method trains, and the environment steps it spends.

The policy is a 16-hidden tanh MLP (anv1.Mlp, tanh outputs), or for the methods named *_recurrent the
same net as an Elman net (MlpShape(..., recurrent=True), stepped by anv1.RecurrentMlp: the hidden layer's
last values feed back, the memory starts empty in every episode). A discrete action is the argmax of the
outputs; a continuous one maps each tanh output from [-1, 1] onto its action bounds. Every method's
genome is a flat vector in anv1's MlpShape layout, so pycma's and PyGAD's solutions run through the very
same forward pass as ANv1's.

A population is evaluated in lockstep, one gymnasium environment per individual, so that one
forward_population (or RecurrentMlp.step) call per time step serves all of them. All the individuals of one generation start
from the same seeded state (common random numbers, as Flappy's one pipe sequence per generation): the
ranking then compares policies, not start states. The final policy is scored on fresh seeds that no
generation used, outside the budget.
"""
from __future__ import annotations

import gymnasium as gym
import numpy as np

import anv1

HIDDEN = 16


class BudgetSpent(Exception):
    """The step budget ran out during a generation; the methods end there, without that generation."""


class StepBudget:
    """Environment steps a run may spend. A time step of the lockstep evaluation that would go past the
    total raises BudgetSpent instead, so no run exceeds its budget; the generation it cut short is not
    told to the method, and its steps count as used."""

    def __init__(self, total: int):
        self.total, self.used = int(total), 0

    def charge(self, steps: int) -> None:
        if self.used + steps > self.total:
            raise BudgetSpent
        self.used += steps


def generation_seed(run_seed: int, generation: int) -> int:
    """The start state of every episode of one training generation."""
    return int(np.random.SeedSequence([run_seed, 0, generation]).generate_state(1)[0])


def fresh_seeds(run_seed: int, count: int) -> list[int]:
    """Seeds for scoring the final policy; the tag 1 keeps them apart from generation_seed's 0."""
    return [int(s) for s in np.random.SeedSequence([run_seed, 1]).generate_state(count)]


class Task:
    """One gymnasium environment id, its policy shape, and lockstep evaluation of genomes on it."""

    def __init__(self, env_id: str, recurrent: bool = False):
        self.env_id = env_id
        self.recurrent = recurrent
        self._envs: list[gym.Env] = []
        probe = self._grow(1)[0]
        obs, act = probe.observation_space, probe.action_space
        self.discrete = isinstance(act, gym.spaces.Discrete)
        outputs = int(act.n) if self.discrete else int(np.prod(act.shape))
        if not self.discrete:
            self._low = np.asarray(act.low, dtype=np.float64)
            self._high = np.asarray(act.high, dtype=np.float64)
        self.shape = anv1.MlpShape([int(np.prod(obs.shape)), HIDDEN, outputs], hidden="tanh", output="tanh",
                                   recurrent=recurrent)
        self.mlp = None if recurrent else anv1.Mlp(self.shape)

    @property
    def num_params(self) -> int:
        return self.shape.num_params

    def _grow(self, n: int) -> list[gym.Env]:
        # Environments are made once and reused: making a MuJoCo one parses its XML.
        while len(self._envs) < n:
            self._envs.append(gym.make(self.env_id))
        return self._envs[:n]

    def actions(self, outputs: np.ndarray):
        if self.discrete:
            return np.argmax(outputs, axis=1)
        return self._low + (outputs.astype(np.float64) + 1.0) * 0.5 * (self._high - self._low)

    def evaluate(self, genomes, seeds: list[int], budget: StepBudget | None) -> np.ndarray:
        """The return of genome i on one episode started from seeds[i]. Charges `budget` (if any) with each
        time step before taking it; raises BudgetSpent when it runs out."""
        genomes = np.ascontiguousarray(genomes, dtype=np.float32)
        n = genomes.shape[0]
        envs = self._grow(n)
        obs = np.stack([np.asarray(env.reset(seed=s)[0], dtype=np.float32) for env, s in zip(envs, seeds)])
        returns = np.zeros(n)
        active = np.arange(n)
        # One lane per episode, each from an empty memory; ended episodes keep stepping on their last
        # observation (their outputs are not used), so that the lanes stay aligned with the rows.
        net = anv1.RecurrentMlp(self.shape, lanes=n) if self.recurrent else None
        while active.size:
            if budget is not None:
                budget.charge(active.size)
            outputs = net.step(genomes, obs)[active] if net else self.mlp.forward_population(genomes[active], obs[active])
            acts = self.actions(outputs)
            still = []
            for k, i in enumerate(active):
                o, r, terminated, truncated, _ = envs[i].step(acts[k])
                obs[i] = o
                returns[i] += float(r)
                if not (terminated or truncated):
                    still.append(i)
            active = np.asarray(still, dtype=np.int64)
        return returns

    def score(self, genome, run_seed: int, episodes: int) -> tuple[float, float]:
        """The final policy's mean (and standard deviation of the) return over `episodes` fresh episodes;
        these steps are not part of the training budget."""
        returns = self.evaluate(np.tile(np.asarray(genome, dtype=np.float32), (episodes, 1)),
                                fresh_seeds(run_seed, episodes), None)
        return float(returns.mean()), float(returns.std())

    def close(self) -> None:
        for env in self._envs:
            env.close()
        self._envs = []
