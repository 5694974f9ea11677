"""anv1/FlappyBird-v0 and the FlappyGame it steps."""
import threading
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import anv1  # noqa: F401  (registers the environments)
from anv1._flappy import FlappyGame
from anv1.envs.errors import ClosedEnvironmentError, ResetNeeded
from anv1.envs.flappy_bird import FlappyBirdEnv


def hover(obs):
    """Flap when the bird's top is more than ~10 px below the next gap's centre (passes dozens of pipes)."""
    return int(obs[0] > obs[2] + 0.02)


def run_episode(env, policy, **reset_kwargs):
    obs, info = env.reset(**reset_kwargs)
    observations, rewards = [obs], []
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        observations.append(obs)
        rewards.append(reward)
        if terminated or truncated:
            return np.array(observations), np.array(rewards), terminated, truncated, info


def test_gymnasium_check_env_passes():
    env = gymnasium.make("anv1/FlappyBird-v0", render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # the checker's warnings count as failures too
        check_env(env.unwrapped, skip_render_check=False)


def test_spaces():
    env = gymnasium.make("anv1/FlappyBird-v0")
    assert env.action_space == gymnasium.spaces.Discrete(2)
    assert env.observation_space.shape == (3,) and env.observation_space.dtype == np.float32


def test_observations_stay_within_bounds_and_reach_them():
    env = FlappyBirdEnv(max_frames=2000)
    low, high = env.observation_space.low, env.observation_space.high
    rng = np.random.default_rng(3)
    seen = []
    policies = [lambda o: 1, lambda o: 0, hover] + [lambda o, r=rng: int(r.random() < 0.1)] * 6
    for k, policy in enumerate(policies):
        obs, *_ = run_episode(env, policy, seed=k)
        seen.append(obs)
    seen = np.concatenate(seen)
    assert np.all(seen >= low) and np.all(seen <= high), (seen.min(0), seen.max(0), low, high)
    # The bounds are the features' real range, not a guess: flapping always climbs past the ceiling's
    # edge to within 2 px of feature 0's low (the bound is the worst case, a last flap from y = 0), never
    # flapping lands on the floor (its high), and the pipe x bound is met within a few frames of scrolling.
    assert seen[:, 0].min() - low[0] < 2.0 / 512
    assert high[0] - seen[:, 0].max() < 1e-3
    assert seen[:, 1].min() - low[1] < 8.0 / 450


def test_return_is_the_birds_fitness_and_info_counts():
    env = FlappyBirdEnv()
    _, rewards, terminated, truncated, info = run_episode(env, hover, seed=11)
    bird = env.game.bird(0)
    assert terminated and not truncated and not bird.alive
    assert rewards.sum() == bird.fitness == info["fitness"]
    assert bird.fitness == bird.frames + 25 * bird.pipes
    assert info["pipes"] == bird.pipes and info["frame"] == env.game.frame
    assert bird.pipes >= 1  # the hover policy passes pipes, so the +25 rewards are exercised
    assert set(np.unique(rewards)) <= {0.0, 1.0, 26.0}


def test_truncated_at_max_frames():
    env = FlappyBirdEnv(max_frames=60)
    observations, rewards, terminated, truncated, info = run_episode(env, hover, seed=0)
    assert truncated and not terminated
    assert len(rewards) == 60 and info["frame"] == 60


def test_same_seed_same_episode():
    def episode(seed):
        env = FlappyBirdEnv()
        rng = np.random.default_rng(99)
        return run_episode(env, lambda o: int(rng.random() < 0.12), seed=seed)

    a, b, c = episode(5), episode(5), episode(6)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])
    assert a[4]["pipe_seed"] == b[4]["pipe_seed"] != c[4]["pipe_seed"]


def test_reset_seed_semantics():
    env = FlappyBirdEnv()
    _, first = env.reset(seed=42)
    _, again = env.reset(seed=42)
    assert first["pipe_seed"] == again["pipe_seed"]
    _, cont = env.reset()  # no seed: the generator goes on
    assert cont["pipe_seed"] != first["pipe_seed"]
    other = FlappyBirdEnv()
    other.reset(seed=42)
    assert other.reset()[1]["pipe_seed"] == cont["pipe_seed"]
    # The pipes follow the pipe seed: gaps are what flappy_pipe_gaps predicts for it.
    env.reset(options={"pipe_seed": 1234})
    assert env.game.gap_history == FlappyGame.pipe_gaps(1234, 2)


def mlp_policy(params, obs):
    """A 3-4-1 tanh/sigmoid net in numpy; the baseline flaps when the output is <= 0.5."""
    w1, b1, w2, b2 = params
    out = 1.0 / (1.0 + np.exp(-(np.tanh(obs @ w1 + b1) @ w2 + b2)))
    return out <= 0.5


def test_pipe_seed_flies_a_cli_generation_like_the_shared_game():
    """The env flying the pipes of generation g gives each policy the fitness it earns as one bird of
    that generation's shared game (what `anv1 flappy train` plays: all birds on pipe_seed(seed, g))."""
    rng = np.random.default_rng(7)
    policies = [(rng.normal(0, 3, (3, 4)), rng.normal(0, 3, 4), rng.normal(0, 3, 4), rng.normal()) for _ in range(8)]
    pipe_seed = FlappyGame.pipe_seed(3, 2)
    game = FlappyGame(num_birds=len(policies), pipe_seed=pipe_seed)
    while not game.done:
        obs = game.observe()
        game.step(np.array([mlp_policy(p, obs[i]) for i, p in enumerate(policies)], dtype=np.uint8))
    shared = game.fitness()
    env = FlappyBirdEnv()
    for i, p in enumerate(policies):
        _, rewards, *_ = run_episode(env, lambda o: int(mlp_policy(p, o)), options={"pipe_seed": pipe_seed})
        assert rewards.sum() == shared[i]
    assert len(set(shared)) > 1  # the policies differ, so the comparison is not vacuous


def test_render_rgb_array():
    env = FlappyBirdEnv(render_mode="rgb_array", render_scale=2)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (1024, 576, 3) and frame.dtype == np.uint8
    env.step(1)
    assert not np.array_equal(env.render(), frame)  # the bird moved


def test_wrong_use_raises_python_errors():
    env = FlappyBirdEnv()
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(0)
    with pytest.raises(gymnasium.error.ResetNeeded):
        env.step(0)
    env.reset(seed=0)
    for bad in (2, -1, 0.5, "flap", None, np.array([0, 1])):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    with pytest.raises(ValueError, match="pipe_seed"):
        env.reset(options={"pipe_seed": -1})
    with pytest.raises(ValueError, match="options"):
        env.reset(options={"pipe": 1})
    with pytest.raises(ValueError, match="max_frames"):
        FlappyBirdEnv(max_frames=0)
    with pytest.raises(ValueError, match="render_mode"):
        FlappyBirdEnv(render_mode="human")
    with pytest.raises(ValueError, match="render_scale"):
        FlappyBirdEnv(render_scale=9)
    _, _, terminated, _, _ = run_episode(env, lambda o: 1, seed=0)
    with pytest.raises(ResetNeeded, match="episode ended"):
        env.step(0)
    env.close()
    env.close()  # closing twice is harmless
    for call in (lambda: env.step(0), lambda: env.reset(seed=0), env.render):
        with pytest.raises(RuntimeError, match="close"):
            call()
    with pytest.raises(ClosedEnvironmentError):
        env.reset()


def test_flappy_game_binding_checks_its_arguments():
    game = FlappyGame(num_birds=3, pipe_seed=1)
    assert game.observe().shape == (3, 3) and game.observe().dtype == np.float32
    with pytest.raises(ValueError, match="flap"):
        game.step(np.zeros(2, dtype=np.uint8))
    game.step(np.array([True, False, True]))  # bool and wider integer arrays convert
    game.step(np.array([0, 1, 0], dtype=np.int64))
    assert game.frame == 2
    with pytest.raises(IndexError):
        game.bird(3)
    with pytest.raises(ValueError, match="num_birds"):
        FlappyGame(num_birds=0)
    with pytest.raises(ValueError, match="scale"):
        game.render(scale=0)
    while not game.done:
        game.step(np.ones(3, dtype=np.uint8))
    with pytest.raises(RuntimeError, match="over"):
        game.step(np.ones(3, dtype=np.uint8))
    assert not game.alive_mask().any() and game.pipes().dtype == np.int32


def test_gymnasiums_sync_vector_env_autoresets():
    """No anv1 vector env (see flappy_bird's notes): gymnasium's own sync vectorisation serves."""
    envs = gymnasium.make_vec("anv1/FlappyBird-v0", num_envs=3, vectorization_mode="sync")
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (3, 3)
    ended = np.zeros(3, dtype=bool)
    for _ in range(80):  # always flapping hits the ceiling within a few dozen frames
        obs, rewards, terminated, truncated, _ = envs.step(np.ones(3, dtype=np.int64))
        ended |= terminated
    assert ended.all() and obs.shape == (3, 3)
    envs.close()


def test_games_on_two_threads_give_the_sequential_numbers():
    """step() runs without the GIL: two threads fly two games at once, each as it flies alone."""
    def fly(seed, out):
        game = FlappyGame(num_birds=64, pipe_seed=seed)
        rng = np.random.default_rng(seed)
        while not game.done:
            obs = game.observe()
            game.step((obs[:, 0] > obs[:, 2] + rng.normal(0.02, 0.03, 64)).astype(np.uint8))
        out[seed] = game.fitness()

    alone, together = {}, {}
    for seed in (1, 2):
        fly(seed, alone)
    threads = [threading.Thread(target=fly, args=(seed, together)) for seed in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for seed in (1, 2):
        np.testing.assert_array_equal(alone[seed], together[seed])


def test_stub_types_the_game():
    import ast
    import os

    stub = open(os.path.join(os.path.dirname(anv1.__file__), "_flappy.pyi")).read()
    ast.parse(stub)
    assert "def observe(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, 3)" in stub
    assert "def pipe_seed(run_seed: int, generation: int) -> int:" in stub
    assert "Plays one frame" in stub
