"""anv1/HeadCentering-v0 on the simulated NAO head. A HeadWorld costs ~70 ms to build: envs are shared."""
import math
import subprocess
import sys
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import anv1  # noqa: F401  (registers the environments)
from anv1.envs.errors import ResetNeeded

STARTS = ("left", "center", "right")


def centring_action(cell_index):
    """The cell-to-action rule from the ground truth, written here independently of the library:
    object in the left column -> move left (0), centre -> stay (1), right -> move right (2)."""
    return 1 if cell_index == 9 else cell_index % 3


@pytest.fixture(scope="module")
def env():
    e = gymnasium.make("anv1/HeadCentering-v0", render_mode="rgb_array")
    yield e
    e.close()


@pytest.mark.parametrize("observation", ["image", "locnet"])
def test_gymnasium_check_env_passes(observation):
    env = gymnasium.make("anv1/HeadCentering-v0", observation=observation, render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures too
        check_env(env.unwrapped, skip_render_check=False)
    env.close()


def test_spaces(env):
    assert env.action_space == gymnasium.spaces.Discrete(3)
    assert env.observation_space.shape == (64, 64, 3) and env.observation_space.dtype == np.uint8


@pytest.mark.parametrize("start", STARTS)
def test_hand_written_controller_scores_500_from_every_start(env, start):
    for seed in (1, 2):
        obs, info = env.reset(seed=seed, options={"start": start})
        assert info["start"] == start
        total, steps = 0.0, 0
        while True:
            obs, reward, terminated, truncated, info = env.step(centring_action(info["cell_index"]))
            total += reward
            steps += 1
            if terminated or truncated:
                break
        assert (steps, truncated, terminated) == (5, True, False)  # the paper's 5 perceive-act steps
        assert total == 500.0
        assert info["cell_index"] % 3 == 1  # the object ends in the centre column


def test_reward_is_judged_on_the_ground_truth(env):
    _, info = env.reset(seed=3, options={"start": "left"})
    assert info["cell_index"] % 3 == 0
    yaw = info["yaw"]
    _, reward, *_ , info = env.step(2)  # the wrong way: the object leaves further left
    assert reward == 0.0
    assert info["yaw"] == pytest.approx(yaw - math.radians(10), abs=0.01)


def test_same_seed_same_episode():
    def episode(env, seed, actions):
        obs, info = env.reset(seed=seed)
        frames, rewards = [obs], []
        for a in actions:
            obs, reward, *_ = env.step(a)
            frames.append(obs)
            rewards.append(reward)
        return np.array(frames), rewards, info["start"]

    a = gymnasium.make("anv1/HeadCentering-v0")
    b = gymnasium.make("anv1/HeadCentering-v0")
    actions = [0, 1, 2, 2, 1]
    fa, ra, sa = episode(a, 21, actions)
    fb, rb, sb = episode(b, 21, actions)
    np.testing.assert_array_equal(fa, fb)
    assert ra == rb and sa == sb
    fa2, ra2, _ = episode(a, 21, actions)  # reset(seed=s) again on the same env: the same episode
    np.testing.assert_array_equal(fa, fa2)
    fc, _, _ = episode(a, None, actions)  # no seed: the generator goes on to another scene
    assert not np.array_equal(fa[0], fc[0])
    a.close()
    b.close()


def test_start_is_drawn_from_the_seed():
    env = gymnasium.make("anv1/HeadCentering-v0")
    starts = {env.reset(seed=s)[1]["start"] for s in range(12)}
    assert starts == set(STARTS)
    obs, info = env.reset(seed=4)
    again, _ = env.reset(seed=4, options={"start": info["start"]})
    np.testing.assert_array_equal(obs, again)  # giving the drawn start changes nothing else
    env.close()


def test_locnet_observation():
    env = gymnasium.make("anv1/HeadCentering-v0", observation="locnet")
    obs, info = env.reset(seed=0, options={"start": "right"})
    assert obs.shape == (10,) and obs.dtype == np.float32
    assert obs.sum() == pytest.approx(1.0, abs=1e-5)
    assert int(np.argmax(obs)) == info["cell_index"]
    env.close()


def test_render_is_the_camera_frame(env):
    obs, _ = env.reset(seed=5)
    frame = env.render()
    assert frame.shape == (64, 64, 3) and frame.dtype == np.uint8
    np.testing.assert_array_equal(frame, obs)


def test_wrong_use_raises_python_errors():
    raw = gymnasium.make("anv1/HeadCentering-v0").unwrapped
    with pytest.raises(RuntimeError, match="before reset"):
        raw.step(1)
    with pytest.raises(ResetNeeded):
        raw.step(1)
    raw.reset(seed=0)
    for bad in (3, -1, 1.5, "left", None):
        with pytest.raises(ValueError, match="action"):
            raw.step(bad)
    with pytest.raises(ValueError, match="start"):
        raw.reset(options={"start": "up"})
    raw.close()
    with pytest.raises(RuntimeError, match="close"):
        raw.step(1)
    with pytest.raises(gymnasium.error.ClosedEnvironmentError):
        raw.reset()
    with pytest.raises(ValueError, match="observation"):
        gymnasium.make("anv1/HeadCentering-v0", observation="depth")
    with pytest.raises(ValueError, match="^width must be"):
        gymnasium.make("anv1/HeadCentering-v0", width=4)


def test_head_world_binding_checks_its_arguments():
    from anv1.head import HeadWorld, reward_center

    with pytest.raises(ValueError, match="command"):
        HeadWorld().apply(3)
    with pytest.raises(ValueError, match="start"):
        HeadWorld().reset("up", 0)
    assert [reward_center(3, a) for a in range(3)] == [100.0, 0.0, 0.0]
    assert [reward_center(9, a) for a in range(3)] == [0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="cell"):
        reward_center(10, 0)


def test_head_world_renders_when_libglx_is_already_loaded():
    """MuJoCo 2.2's GL loader binds GLX whenever libGLX is in the process (anv1._flappy's OpenCV brings it
    in), unless OSMesa is global; anv1._head makes it so. In a fresh process: GLX first, then the head."""
    script = (
        "import ctypes, gymnasium, anv1\n"
        "ctypes.CDLL('libGLX.so.0')\n"
        "f = gymnasium.make('anv1/FlappyBird-v0'); f.reset(seed=0)\n"
        "h = gymnasium.make('anv1/HeadCentering-v0'); obs, _ = h.reset(seed=0)\n"
        "print(int(obs.std() > 0))\n"
    )
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "1"  # a real frame, not a blank buffer


def test_stub_types_the_head_world():
    import ast
    import os

    stub = open(os.path.join(os.path.dirname(anv1.__file__), "_head.pyi")).read()
    ast.parse(stub)
    assert "def __init__(self, *, width: int = 64, height: int = 64" in stub
    assert "def render(self) -> Annotated[NDArray[numpy.uint8], dict(shape=(None, None, 3)" in stub
