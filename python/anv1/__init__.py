"""anv1: Accelerated Neuroevolution (ANv1) for robot learning."""
from ._evolve import MlpShape, __version__
from . import envs  # registers anv1/FlappyBird-v0 and anv1/HeadCentering-v0 (nothing heavy loads)

__all__ = ["MlpShape", "__version__", "LocNet"]


def __getattr__(name: str):
    # Loaded on first use, so that `import anv1` loads neither OpenCV's DNN nor MuJoCo.
    if name == "LocNet":
        from ._locnet import LocNet

        return LocNet
    if name == "head":
        import importlib

        return importlib.import_module(".head", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
