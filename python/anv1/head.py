"""The simulated NAO head (MuJoCo 2.2, OSMesa): importing this module loads both.

``import anv1`` does not import it; anv1/HeadCentering-v0 imports it when an environment is made.
"""
from ._head import COMMAND_NAMES, START_SIDES, GroundTruth, HeadWorld, reward_center

__all__ = ["COMMAND_NAMES", "START_SIDES", "GroundTruth", "HeadWorld", "reward_center"]
