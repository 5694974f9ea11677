"""The simulated NAO head (MuJoCo 2.2): importing this module loads MuJoCo; each HeadWorld draws in a
render process of its own (OSMesa).

``import anv1`` does not import it; anv1/HeadCentering-v0 imports it when an environment is made.
"""
from ._head import COMMAND_NAMES, START_SIDES, GroundTruth, HeadWorld, reward_center

__all__ = ["COMMAND_NAMES", "START_SIDES", "GroundTruth", "HeadWorld", "reward_center"]
