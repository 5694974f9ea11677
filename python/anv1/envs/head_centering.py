"""anv1/HeadCentering-v0: the paper's object-centering task on the simulated NAO head."""
from __future__ import annotations

from typing import Any, Optional, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .errors import ClosedEnvironmentError, ResetNeeded

#: The perceive-act steps of one episode in the paper; registered as max_episode_steps.
EPISODE_STEPS = 5
OBSERVATIONS = ("image", "locnet")


class HeadCenteringEnv(gym.Env[np.ndarray, np.int64]):
    """Turn the NAO head so that the object ends in the centre column of the camera image.

    Observation: the camera frame, (height, width, 3) uint8 (``observation="image"``), or LocNet's 10
    probabilities of that frame in cell order (``observation="locnet"``, float32 in [0, 1]).
    Actions, the control net's output order: 0 move left (yaw + 10 deg), 1 no movement, 2 move right.
    Reward: anv1's reward_center judged on the simulator's ground-truth cell before the action, as the
    CLI does in simulation: +100 for the action that centres the object (left column -> move left,
    centre -> no movement, right -> move right), 0 otherwise and when the object is out of view.

    An episode is the paper's 5 perceive-act steps: the registration's max_episode_steps=5 truncates it
    (TimeLimit). The state after 5 steps is not terminal, so truncation, not termination, is what an
    agent that bootstraps needs; gymnasium.make(..., max_episode_steps=k) changes the length.

    reset(seed=s, options={"start": "left"|"center"|"right"}): the scene (object look, depth, jitter)
    and, when not given, the start side are drawn from ``self.np_random``.
    info: the ground-truth cell (name and index), u, v, bearing, yaw and the start side.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, render_mode: Optional[str] = None, observation: str = "image", width: int = 64,
                 height: int = 64, locnet_card: Optional[str] = None) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if observation not in OBSERVATIONS:
            raise ValueError(f"observation must be 'image' or 'locnet', got {observation!r}")
        from .. import head  # MuJoCo loads here, not at `import anv1`

        self._head = head
        self.render_mode = render_mode
        self.observation_mode = observation
        self._world: Optional[head.HeadWorld] = head.HeadWorld(width=width, height=height)
        self._locnet = None
        if observation == "locnet":
            from .._locnet import LocNet

            self._locnet = LocNet(locnet_card)
            self.observation_space: spaces.Space = spaces.Box(0.0, 1.0, shape=(10,), dtype=np.float32)
        else:
            self.observation_space = spaces.Box(0, 255, shape=(height, width, 3), dtype=np.uint8)
        self.action_space = spaces.Discrete(3)
        self._frame: Optional[np.ndarray] = None
        self._start: Optional[str] = None
        self._closed = False

    @property
    def world(self):
        """The anv1.head.HeadWorld underneath (None once closed)."""
        return self._world

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[np.ndarray, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("HeadCentering: reset() after close()")
        super().reset(seed=seed)
        options = options or {}
        unknown = set(options) - {"start"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)}; HeadCentering takes 'start'")
        start = options.get("start")
        if start is not None and start not in self._head.START_SIDES:
            raise ValueError(f"options['start'] must be 'left', 'center' or 'right', got {start!r}")
        # Both draws happen whether or not a start is given, so a seed gives the same scene from every
        # start, and reset(seed=s) equals reset(seed=s, options={"start": <the side it drew>}).
        drawn = self._head.START_SIDES[int(self.np_random.integers(0, 3))]
        scene_seed = int(self.np_random.integers(0, 2**64, dtype=np.uint64))
        start = drawn if start is None else start
        assert self._world is not None
        self._world.reset(start, scene_seed)
        self._start = start
        self._frame = self._world.render()
        return self._observation(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("HeadCentering: step() after close()")
        if self._frame is None:
            raise ResetNeeded("HeadCentering: step() before reset()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0 (move left), 1 (no movement) or 2 (move right), got {action!r}")
        assert self._world is not None
        truth = self._world.ground_truth()  # judged where the object was when the action was chosen
        reward = self._head.reward_center(truth.cell_index, int(action))
        self._world.apply(int(action))
        self._frame = self._world.render()
        return self._observation(), reward, False, False, self._info()

    def render(self) -> Optional[np.ndarray]:
        if self._closed:
            raise ClosedEnvironmentError("HeadCentering: render() after close()")
        if self.render_mode is None:
            gym.logger.warn("HeadCentering: render() without a render_mode; make the env with render_mode='rgb_array'")
            return None
        if self._frame is None:
            raise ResetNeeded("HeadCentering: render() before reset()")
        return self._frame.copy()

    def close(self) -> None:
        # Frees the GL context and MuJoCo data now rather than at garbage collection.
        self._world = None
        self._locnet = None
        self._closed = True

    def _observation(self) -> np.ndarray:
        assert self._frame is not None
        if self._locnet is None:
            return self._frame.copy()
        return self._locnet.classify(self._frame).probs

    def _info(self) -> dict[str, Any]:
        assert self._world is not None
        truth = self._world.ground_truth()
        return {"cell": truth.cell, "cell_index": truth.cell_index, "u": truth.u, "v": truth.v,
                "bearing": truth.bearing, "yaw": self._world.yaw, "start": self._start}
