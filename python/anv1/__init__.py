"""anv1: Accelerated Neuroevolution (ANv1) for robot learning.

Populations are numpy arrays of shape (N, P), one row per individual::

    import anv1
    es = anv1.flappy.anv1_strategy(seed=1)
    for g in range(75):
        population = es.ask()
        es.tell(anv1.flappy.evaluate(population, es.shape, seed=1, generation=es.generation))

``import anv1`` also registers the gymnasium environments ``anv1/FlappyBird-v0`` and
``anv1/HeadCentering-v0``; the head world (MuJoCo) and LocNet (OpenCV DNN) load on first use.
"""
from ._evolve import (
    Anv1Strategy,
    Anv2Strategy,
    BatchuStrategy,
    FormatError,
    Mlp,
    MlpShape,
    RecurrentMlp,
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
from . import envs  # registers anv1/FlappyBird-v0 and anv1/HeadCentering-v0 (nothing heavy loads)

__all__ = [
    "Anv1Strategy", "Anv2Strategy", "BatchuStrategy", "FormatError", "LocNet", "Mlp", "MlpShape", "RecurrentMlp",
    "Rng", "Winner", "__version__", "checkered_crossover", "derive_seed", "flappy", "layer_swap_crossover", "mutate", "mutate_rows",
    "random_genome", "random_population", "roulette_select", "winner_index",
]


def __getattr__(name: str):
    # Loaded on first use, so that `import anv1` loads neither OpenCV's DNN nor MuJoCo.
    if name == "LocNet":
        from ._locnet import LocNet

        return LocNet
    if name == "head":
        import importlib

        return importlib.import_module(".head", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
