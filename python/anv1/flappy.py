"""Flappy Bird for neuroevolution: the fast population evaluation and the CLI's presets.

    import anv1
    s = anv1.flappy.anv1_strategy(seed=3)                  # as `anv1 flappy train --seed 3`
    for g in range(75):
        pop = s.ask()                                      # (50, 251) float32
        s.tell(anv1.flappy.evaluate(pop, s.shape, 3, s.generation))

The presets are the library's own (anv1/tasks/flappy_presets.hpp), the ones the CLI builds its runs
from, so the loop above gives the numbers of the CLI's generations.csv.
"""
from __future__ import annotations

from ._evolve import Anv1Strategy, BatchuStrategy, MlpShape
from ._flappy import (
    ANV1_HIDDEN,
    ANV1_INIT_SCALE,
    ANV1_MUTATION_MAGNITUDE,
    BATCHU_HIDDEN,
    MAX_FRAMES,
    ROYAL_FAMILY,
    FlappyResult,
    anv1_config,
    batchu_config,
    evaluate,
    pipe_seed,
    policy_shape,
)

__all__ = [
    "ANV1_HIDDEN", "ANV1_INIT_SCALE", "ANV1_MUTATION_MAGNITUDE", "BATCHU_HIDDEN", "MAX_FRAMES", "ROYAL_FAMILY",
    "FlappyResult", "PRESETS", "anv1_config", "anv1_strategy", "baseline_strategy", "batchu_config",
    "batchu_strategy", "evaluate", "make_strategy", "pipe_seed", "policy_shape",
]


def anv1_strategy(seed: int, population: int = 50, hidden: int = ANV1_HIDDEN,
                  mutation_magnitude: float = ANV1_MUTATION_MAGNITUDE, init_scale: float = ANV1_INIT_SCALE,
                  resistance_floor: float = 0.0) -> Anv1Strategy:
    """ANv1 as `anv1 flappy train --algo anv1 --seed SEED` runs it (the flags of the same names)."""
    return Anv1Strategy(policy_shape(hidden), seed,
                        **anv1_config(population, mutation_magnitude, init_scale, resistance_floor))


def baseline_strategy(seed: int, population: int = 50, hidden: int = BATCHU_HIDDEN,
                      crossover: str = "aliased") -> BatchuStrategy:
    """The Batchu 2017 baseline as `anv1 flappy train --algo batchu --seed SEED` runs it: the original
    code as written (crossover 'aliased'); crossover='intended' is the CLI's --crossover intended."""
    return BatchuStrategy(policy_shape(hidden), seed, **batchu_config(population, crossover))


batchu_strategy = baseline_strategy

#: The CLI's --algo values and the presets they select.
PRESETS = {"anv1": anv1_strategy, "batchu": baseline_strategy}


def make_strategy(algo: str, seed: int, **options) -> Anv1Strategy | BatchuStrategy:
    """The preset of `anv1 flappy train --algo ALGO` ("anv1" or "batchu"); `options` are that preset's
    keyword arguments (population, hidden, ...)."""
    try:
        preset = PRESETS[algo]
    except KeyError:
        raise ValueError(f"algo must be one of {sorted(PRESETS)}, got {algo!r}") from None
    return preset(seed, **options)
