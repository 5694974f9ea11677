"""anv1: Accelerated Neuroevolution (ANv1) for robot learning."""
from ._evolve import MlpShape, __version__

__all__ = ["MlpShape", "__version__"]
