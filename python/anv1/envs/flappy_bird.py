"""anv1/FlappyBird-v0: one bird of the paper's baseline game (Batchu 2017) on anv1's Box2D engine.

No vector env of N birds in one shared game: gymnasium's VectorEnv restarts each sub-environment on
its own when its episode ends (autoreset), while the others fly on. A bird of a shared game cannot
restart: the game is one pipe sequence from frame 0 for every bird, so a bird reborn at frame k would
meet pipes mid-sequence, an episode reset() never gives. Proper autoreset needs one game per
sub-environment, which is what ``gymnasium.make_vec("anv1/FlappyBird-v0", num_envs=n,
vectorization_mode="sync")`` already is. Where all birds start together and a generation ends with
its last bird (neuroevolution), the shared game is ``anv1.flappy.evaluate``.
"""
from __future__ import annotations

from typing import Any, Optional, SupportsFloat

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from .. import _flappy
from .errors import ClosedEnvironmentError, ResetNeeded

#: The CLI's frame cap (FlappyConfig.max_frames): an episode is truncated there.
DEFAULT_MAX_FRAMES = 10000


def observation_bounds(config: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """The values FlappyGame.observe's 3 features can take under ``config`` (FlappyGame.config).

    Derived from src/env/flappy/flappy_game.cpp:
      0. bird height y / H - 0.5 with y capped at H: a living bird is at most at the floor
         (ground_y - bird_height, where it lands) and at least one upward move above the ceiling's
         edge (a bird still touching y >= -hitbox_inset moves by at most its fastest upward velocity
         before the ceiling kills it the next frame).
      1. next pipe x / D - 0.5: a pipe stays "next" until its right edge has passed the bird's x, so
         its x is above bird_x - pipe_width - scroll_speed, less scroll_speed while the first pipe
         reads early; at most the farthest x a pipe is placed at.
      2. gap centre / H - 0.5: gap tops are drawn from gap_top_min..gap_top_max.
    Bounds widen by 1e-5 against float rounding of Box2D's positions (the landed bird's 380.48 px).
    """
    h, d = config["obs_height_scale"], config["obs_distance_scale"]
    up = min(0.0, config["flap_velocity"], config["bird_start_velocity"])
    y_low = -config["hitbox_inset"] + up if config["ceiling_kills"] else -np.inf
    y_high = min(h, config["ground_y"] - config["bird_height"])
    lead = config["scroll_speed"] if config["first_pipe_read_early"] else 0.0
    x_low = config["bird_x"] - config["pipe_width"] - config["scroll_speed"] - lead
    x_high = max(config["first_pipe_x"], config["second_pipe_x"], config["spawn_x"])
    half_gap = 0.5 * config["pipe_gap"]
    g_low = min(h, config["gap_top_min"] + half_gap)
    g_high = min(h, config["gap_top_max"] + half_gap)
    low = np.array([min(h, y_low) / h, x_low / d, g_low / h], dtype=np.float64) - 0.5 - 1e-5
    high = np.array([y_high / h, x_high / d, g_high / h], dtype=np.float64) - 0.5 + 1e-5
    return low.astype(np.float32), high.astype(np.float32)


class FlappyBirdEnv(gym.Env[np.ndarray, np.int64]):
    """One bird of the baseline's Flappy Bird.

    Observation: the baseline's 3 features (float32): y / 512 - 0.5, the next pipe's x / 450 - 0.5 and
    its gap centre / 512 - 0.5. Actions: 0 no flap, 1 flap. Reward: the increase of the paper's fitness
    (+1 per frame alive, +25 per pipe passed), so an episode's return is the bird's fitness.
    Terminated when the bird dies; truncated at ``max_frames``.

    reset(seed=s) draws the pipe sequence from ``self.np_random``; reset(options={"pipe_seed": p})
    flies exactly pipe seed p, e.g. ``FlappyGame.pipe_seed(run_seed, generation)`` to meet the pipes of
    a CLI generation.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, render_mode: Optional[str] = None, max_frames: int = DEFAULT_MAX_FRAMES,
                 render_scale: int = 1) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        if not isinstance(render_scale, (int, np.integer)) or not 1 <= render_scale <= 8:
            raise ValueError(f"render_scale must be an integer in 1..8, got {render_scale!r}")
        self.render_mode = render_mode
        self.render_scale = int(render_scale)
        # A throwaway game validates max_frames (ValueError naming it) and gives the constants.
        probe = _flappy.FlappyGame(num_birds=1, pipe_seed=0, max_frames=max_frames)
        self.max_frames = int(max_frames)
        low, high = observation_bounds(probe.config)
        self.observation_space = spaces.Box(low=low, high=high, shape=(3,), dtype=np.float32)
        self.action_space = spaces.Discrete(2)
        self._game: Optional[_flappy.FlappyGame] = None
        self._pipe_seed: Optional[int] = None
        self._fitness = 0.0
        self._closed = False

    @property
    def game(self) -> Optional[_flappy.FlappyGame]:
        """The game being flown (None before the first reset)."""
        return self._game

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[dict[str, Any]] = None) -> tuple[np.ndarray, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("FlappyBird: reset() after close()")
        super().reset(seed=seed)
        options = options or {}
        unknown = set(options) - {"pipe_seed"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)}; FlappyBird takes 'pipe_seed'")
        pipe_seed = options.get("pipe_seed")
        if pipe_seed is None:
            pipe_seed = int(self.np_random.integers(0, 2**64, dtype=np.uint64))
        elif not isinstance(pipe_seed, (int, np.integer)) or not 0 <= int(pipe_seed) < 2**64:
            raise ValueError(f"options['pipe_seed'] must be an integer in [0, 2**64), got {pipe_seed!r}")
        self._pipe_seed = int(pipe_seed)
        self._game = _flappy.FlappyGame(num_birds=1, pipe_seed=self._pipe_seed, max_frames=self.max_frames)
        self._fitness = 0.0
        return self._observation(), self._info()

    def step(self, action: Any) -> tuple[np.ndarray, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._closed:
            raise ClosedEnvironmentError("FlappyBird: step() after close()")
        if self._game is None:
            raise ResetNeeded("FlappyBird: step() before reset()")
        if self._game.done:
            raise ResetNeeded("FlappyBird: step() after the episode ended; call reset()")
        if not self.action_space.contains(action):
            raise ValueError(f"action must be 0 (no flap) or 1 (flap), got {action!r}")
        self._game.step(np.array([int(action)], dtype=np.uint8))
        bird = self._game.bird(0)
        reward = bird.fitness - self._fitness
        self._fitness = bird.fitness
        terminated = not bird.alive
        truncated = bird.alive and self._game.frame >= self.max_frames
        return self._observation(), reward, terminated, truncated, self._info()

    def render(self) -> Optional[np.ndarray]:
        if self._closed:
            raise ClosedEnvironmentError("FlappyBird: render() after close()")
        if self.render_mode is None:
            gym.logger.warn("FlappyBird: render() without a render_mode; make the env with render_mode='rgb_array'")
            return None
        if self._game is None:
            raise ResetNeeded("FlappyBird: render() before reset()")
        return self._game.render(scale=self.render_scale)

    def close(self) -> None:
        self._game = None
        self._closed = True

    def _observation(self) -> np.ndarray:
        assert self._game is not None
        return self._game.observe()[0]

    def _info(self) -> dict[str, Any]:
        assert self._game is not None
        bird = self._game.bird(0)
        return {"pipes": bird.pipes, "frame": self._game.frame, "fitness": bird.fitness,
                # uint64: pipe seeds use all 64 bits, which vector envs' int64 info arrays cannot hold
                "death": bird.death, "pipe_seed": np.uint64(self._pipe_seed)}
