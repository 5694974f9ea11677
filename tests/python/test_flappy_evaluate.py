"""anv1.flappy: the population evaluation and the CLI's presets."""
from __future__ import annotations

import numpy as np
import pytest

import anv1
from anv1 import flappy

SHAPE = flappy.policy_shape(50)


@pytest.fixture(scope="module")
def population():
    return flappy.anv1_strategy(seed=3, population=12).ask()


def test_evaluate_returns_one_float64_fitness_per_row(population):
    f = flappy.evaluate(population, SHAPE, 3, 0)
    assert f.shape == (12,) and f.dtype == np.float64
    assert np.all(f >= 0)
    np.testing.assert_array_equal(f, flappy.evaluate(population, SHAPE, 3, 0))  # deterministic


def test_evaluate_does_not_depend_on_threads_dtype_or_layout(population):
    f = flappy.evaluate(population, SHAPE, 3, 1)
    np.testing.assert_array_equal(f, flappy.evaluate(population, SHAPE, 3, 1, threads=3))
    np.testing.assert_array_equal(f, flappy.evaluate(population.astype(np.float64), SHAPE, 3, 1))
    wide = np.zeros((12, 2 * SHAPE.num_params), np.float32)
    wide[:, ::2] = population
    np.testing.assert_array_equal(f, flappy.evaluate(wide[:, ::2], SHAPE, 3, 1))  # not contiguous: copied
    np.testing.assert_array_equal(f[[3, 7]], flappy.evaluate(population[[3, 7]], SHAPE, 3, 1))  # birds are independent


def test_pipes_follow_seed_and_generation(population):
    a = flappy.evaluate(population, SHAPE, 3, 0, details=True)
    b = flappy.evaluate(population, SHAPE, 3, 5, details=True)
    c = flappy.evaluate(population, SHAPE, 4, 0, details=True)
    assert flappy.pipe_seed(3, 0) == anv1.derive_seed(3, [0]) != flappy.pipe_seed(3, 5)
    # Different pipes give different games unless every bird dies before the first pipe.
    assert (a.frames_played, a.bird_frames) != (b.frames_played, b.bird_frames) or a.metrics["best_pipes"] == 0
    assert c.fitness.shape == (12,)


def test_details_are_consistent(population):
    r = flappy.evaluate(population, SHAPE, 3, 2, details=True)
    np.testing.assert_array_equal(r.fitness, flappy.evaluate(population, SHAPE, 3, 2))
    assert r.pipes.dtype == np.int32 and r.frames.shape == (12,) and len(r.deaths) == 12
    np.testing.assert_array_equal(r.fitness, r.frames + 25 * r.pipes)  # +1 per frame, +25 per pipe
    assert set(r.metrics) == {"best_pipes", "mean_pipes", "frames", "bird_frames"}
    assert r.metrics["best_pipes"] == r.pipes.max() and r.metrics["mean_pipes"] == r.pipes.sum() / 12
    # The game lasts until the last bird dies: its death frame is played but not credited.
    assert r.metrics["frames"] == r.frames_played and r.frames.max() <= r.frames_played <= r.frames.max() + 1
    assert r.metrics["bird_frames"] == r.bird_frames >= r.frames.sum()
    assert all(d in {"none", "ground", "pipe", "ceiling"} for d in r.deaths), r.deaths


def test_max_frames_caps_the_game(population):
    r = flappy.evaluate(population, SHAPE, 3, 0, max_frames=30, details=True)
    assert r.frames_played <= 30 and np.all(r.frames <= 30)


@pytest.mark.parametrize("args, kwargs, error, needle", [
    ((np.zeros((4, 250), np.float32), SHAPE, 1, 0), {}, ValueError, "population has shape (4, 250)"),
    ((np.zeros(251, np.float32), SHAPE, 1, 0), {}, ValueError, "population must be a 2-D array"),
    ((np.zeros((0, 251), np.float32), SHAPE, 1, 0), {}, ValueError, "population must hold at least one"),
    ((np.zeros((4, 251), np.float32), anv1.MlpShape([4, 50, 1]), 1, 0), {}, ValueError, "shape must have 3 inputs"),
    ((np.zeros((4, 251), np.float32), SHAPE, 1, -1), {}, ValueError, "generation must be >= 0"),
    ((np.zeros((4, 251), np.float32), SHAPE, 1, 0), {"max_frames": 0}, ValueError, "max_frames must be"),
    ((np.zeros((4, 251), np.float32), SHAPE, 1, 0), {"threads": 0}, ValueError, "threads must be in 1..1024"),
    ((np.full((4, 251), "x"), SHAPE, 1, 0), {}, TypeError, "population"),
    ((np.zeros((4, 251), complex), SHAPE, 1, 0), {}, TypeError, "population"),
])
def test_evaluate_errors_name_the_argument(args, kwargs, error, needle):
    with pytest.raises(error) as e:
        flappy.evaluate(*args, **kwargs)
    assert needle in str(e.value)


def test_evaluate_rejects_unknown_keywords():
    with pytest.raises(TypeError):
        flappy.evaluate(np.zeros((2, 251), np.float32), SHAPE, 1, 0, frames=10)


def test_presets_are_the_cli_s():
    a = flappy.anv1_strategy(seed=3)
    assert a.shape == anv1.MlpShape([3, 50, 1]) and a.population_size == 50 and a.seed == 3
    assert a.config["royal_family"] == flappy.ROYAL_FAMILY == 4
    assert a.config["mutation_magnitude"] == flappy.ANV1_MUTATION_MAGNITUDE == 3.0
    assert a.config["init_scale"] == flappy.ANV1_INIT_SCALE == 30.0 and a.config["init"] == "uniform"
    assert a.config["resistance_floor"] == 0.0
    assert np.abs(a.ask()).max() > 20  # U(+-30)
    b = flappy.baseline_strategy(seed=3)
    assert b.shape == anv1.MlpShape([3, 7, 1]) and b.num_params == 36 and b.config["crossover"] == "aliased"
    assert b.config["init"] == "glorot_uniform" and b.config["mutation_probability"] == 0.15
    assert flappy.baseline_strategy(seed=3, crossover="intended").config["crossover"] == "intended"
    assert flappy.anv1_strategy(seed=1, population=3).config["royal_family"] == 2  # fewer below 5
    assert set(flappy.PRESETS) == {"anv1", "batchu"}
    np.testing.assert_array_equal(flappy.make_strategy("batchu", 3).ask(), b.ask())
    assert flappy.MAX_FRAMES == 10000


def test_preset_errors_name_the_argument():
    with pytest.raises(ValueError, match="algo must be one of"):
        flappy.make_strategy("cma", 1)
    with pytest.raises(ValueError, match="population must be in 2..1000000, got 1"):
        flappy.anv1_strategy(seed=1, population=1)
    with pytest.raises(ValueError, match="hidden must be in 1..65536, got 0"):
        flappy.policy_shape(0)
    with pytest.raises(ValueError, match="crossover must be"):
        flappy.baseline_strategy(seed=1, crossover="no")
    with pytest.raises(ValueError, match="resistance_floor must be"):
        flappy.anv1_strategy(seed=1, resistance_floor=2)


def test_read_only_population_is_read_in_place(population):
    frozen = population.copy()
    frozen.setflags(write=False)  # what a zero-copy read needs: nothing but the data
    np.testing.assert_array_equal(flappy.evaluate(frozen, SHAPE, 3, 0), flappy.evaluate(population, SHAPE, 3, 0))


def test_concurrent_calls_from_python_threads(population):
    # The GIL is released while the birds fly; calls from several threads give the numbers of one.
    from concurrent.futures import ThreadPoolExecutor
    want = [flappy.evaluate(population, SHAPE, 3, g) for g in range(4)]
    with ThreadPoolExecutor(4) as pool:
        got = list(pool.map(lambda g: flappy.evaluate(population, SHAPE, 3, g), range(4)))
    for w, g in zip(want, got):
        np.testing.assert_array_equal(w, g)
