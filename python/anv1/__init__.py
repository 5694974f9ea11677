"""anv1: Accelerated Neuroevolution (ANv1) for robot learning."""
from ._evolve import (
    Anv1Strategy,
    BatchuStrategy,
    FormatError,
    Mlp,
    MlpShape,
    Rng,
    Winner,
    __version__,
    checkered_crossover,
    derive_seed,
    layer_swap_crossover,
    mutate,
    mutate_rows,
    random_genome,
    random_population,
    roulette_select,
    winner_index,
)
from . import flappy

__all__ = [
    "Anv1Strategy", "BatchuStrategy", "FormatError", "Mlp", "MlpShape", "Rng", "Winner", "__version__",
    "checkered_crossover", "derive_seed", "flappy", "layer_swap_crossover", "mutate", "mutate_rows", "random_genome",
    "random_population", "roulette_select", "winner_index",
]
