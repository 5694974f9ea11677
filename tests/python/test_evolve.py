"""anv1.MlpShape, anv1.Mlp and the strategies' ask/tell API."""
from __future__ import annotations

import copy
import pickle

import numpy as np
import pytest

import anv1

SHAPE = anv1.MlpShape([3, 50, 1])


def sigmoid(x):
    return 1.0 / (1.0 + np.exp(-x))


# --- MlpShape -------------------------------------------------------------------------------------------

def test_shape_properties():
    s = anv1.MlpShape([3, 7, 2], hidden="tanh", output="linear")
    assert s.sizes == [3, 7, 2] and s.hidden == "tanh" and s.output == "linear"
    assert s.num_params == 7 * 4 + 2 * 8 and s.num_layers == 2 and s.inputs == 3 and s.outputs == 2
    assert s.weight_offset(0) == 0 and s.bias_offset(0) == 21 and s.weight_offset(1) == 28
    assert s.weight_count(1) == 14 and s.bias_offset(1) == 42 and s.weight_offset(2) == s.num_params
    assert s.describe() == "3-7-2 tanh/linear"
    assert SHAPE.num_params == 251
    assert repr(s) == "MlpShape([3, 7, 2], hidden='tanh', output='linear')"


def test_shape_equality_hash_and_pickle():
    a, b = anv1.MlpShape([3, 7, 1]), anv1.MlpShape([3, 7, 1], "sigmoid", "sigmoid")
    assert a == b and hash(a) == hash(b) and a != anv1.MlpShape([3, 7, 1], output="tanh") and a != "3-7-1"
    assert pickle.loads(pickle.dumps(a)) == a
    assert copy.deepcopy(a) == a


@pytest.mark.parametrize("kwargs, needle", [
    ({"sizes": [3]}, "sizes must be at least 2 layers"),
    ({"sizes": [3, 0, 1]}, "sizes[1] must be in 1..65536, got 0"),
    ({"sizes": [3, 5, 1], "hidden": "softmax"}, "hidden must be"),
    ({"sizes": [3, 5, 1], "output": "x"}, "output must be"),
])
def test_shape_errors_name_the_argument(kwargs, needle):
    with pytest.raises(ValueError) as e:
        anv1.MlpShape(**kwargs)
    assert needle in str(e.value)


# --- Mlp ------------------------------------------------------------------------------------------------

def numpy_forward(shape, g, x):
    """The genome layout of mlp.hpp by hand: W_l column-major (sizes[l+1] x sizes[l]), then b_l."""
    act = {"sigmoid": sigmoid, "tanh": np.tanh, "relu": lambda v: np.maximum(v, 0), "linear": lambda v: v}
    y = np.asarray(x, dtype=np.float64)
    for l in range(shape.num_layers):
        n_in, n_out = shape.sizes[l], shape.sizes[l + 1]
        w = g[shape.weight_offset(l):shape.bias_offset(l)].reshape(n_in, n_out)  # row j = weights leaving input j
        b = g[shape.bias_offset(l):shape.bias_offset(l) + n_out]
        y = y @ w + b
        y = act[shape.hidden if l + 1 < shape.num_layers else shape.output](y)
    return y


def test_mlp_forward_matches_numpy():
    shape = anv1.MlpShape([4, 6, 5, 2], hidden="tanh", output="sigmoid")
    rng = np.random.default_rng(0)
    g = rng.uniform(-1, 1, shape.num_params).astype(np.float32)
    x = rng.uniform(-1, 1, (9, 4)).astype(np.float32)
    y = anv1.Mlp(shape).forward(g, x)
    assert y.shape == (9, 2) and y.dtype == np.float32
    np.testing.assert_allclose(y, numpy_forward(shape, g.astype(np.float64), x), rtol=1e-5, atol=1e-6)
    one = anv1.Mlp(shape).forward(g, x[3])
    assert one.shape == (2,)
    np.testing.assert_allclose(one, y[3], rtol=1e-6)
    # float64 and list inputs are converted
    np.testing.assert_allclose(anv1.Mlp(shape).forward(g.astype(np.float64), x.tolist()), y, rtol=1e-6)


def test_mlp_forward_population_is_row_by_row_forward():
    rng = np.random.default_rng(1)
    genomes = rng.uniform(-2, 2, (7, SHAPE.num_params)).astype(np.float32)
    x = rng.uniform(-1, 1, (7, 3)).astype(np.float32)
    net = anv1.Mlp(SHAPE)
    y = net.forward_population(genomes, x)
    assert y.shape == (7, 1)
    for i in range(7):
        np.testing.assert_allclose(y[i], net.forward(genomes[i], x[i]), rtol=1e-6)


@pytest.mark.parametrize("genome, inputs, error, needle", [
    (np.zeros(250, np.float32), np.zeros((2, 3)), ValueError, "genome"),
    (np.zeros((1, 251), np.float32), np.zeros((2, 3)), ValueError, "genome must be a 1-D array"),
    (np.zeros(251, np.float32), np.zeros((2, 4)), ValueError, "inputs"),
    (np.zeros(251, np.float32), np.zeros((2, 3, 1)), ValueError, "inputs must be"),
    (np.array(["a"] * 251), np.zeros((2, 3)), TypeError, "genome"),
    (np.zeros(251, np.float32), np.zeros((2, 3), complex), TypeError, "inputs"),
    (None, np.zeros((2, 3)), TypeError, "genome"),
])
def test_mlp_forward_errors_name_the_argument(genome, inputs, error, needle):
    with pytest.raises(error) as e:
        anv1.Mlp(SHAPE).forward(genome, inputs)
    assert needle in str(e.value)


def test_mlp_forward_population_errors():
    net = anv1.Mlp(SHAPE)
    with pytest.raises(ValueError, match="inputs"):
        net.forward_population(np.zeros((3, 251)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="genomes"):
        net.forward_population(np.zeros((3, 250)), np.zeros((3, 3)))


# --- strategies -----------------------------------------------------------------------------------------

def fitness_of(pop):
    """A deterministic stand-in task: higher for genomes near 0.3."""
    return -np.abs(pop - 0.3).sum(axis=1).astype(np.float64)


def run(strategy, generations):
    for _ in range(generations):
        strategy.tell(fitness_of(strategy.ask()))
    return strategy


STRATEGIES = [
    lambda seed=1, **kw: anv1.Anv1Strategy(SHAPE, seed, population=10, **kw),
    lambda seed=1, **kw: anv1.BatchuStrategy(SHAPE, seed, population=10, **kw),
]


@pytest.mark.parametrize("make", STRATEGIES)
def test_ask_is_a_fresh_float32_population(make):
    s = make()
    pop = s.ask()
    assert pop.shape == (10, 251) and pop.dtype == np.float32 and pop.flags.c_contiguous
    before = pop.copy()
    pop[:] = 0  # writing into the copy changes nothing in the strategy
    np.testing.assert_array_equal(s.ask(), before)
    s.tell(fitness_of(before))
    np.testing.assert_array_equal(pop, 0)  # and tell() does not touch an earlier ask()
    assert not np.array_equal(s.ask(), before)


def test_defaults_are_the_library_s():
    a = anv1.Anv1Strategy(SHAPE, 1)
    assert a.config == {"population": 50, "royal_family": 4, "mutation_magnitude": 0.5, "mutation_kind": "uniform",
                        "resistance_start": 0.95, "resistance_step": 0.05, "resistance_floor": 0.5,
                        "resistance_stagnation_low": -0.05, "resistance_stagnation_high": 0.10,
                        "resistance_metric": "winner", "init": "uniform", "init_scale": 1.0,
                        "magnitude_adaptation": "off", "magnitude_min": 1e-3, "magnitude_max": 1e3,
                        "magnitude_increase": pytest.approx(np.exp(1 / 3)), "magnitude_target": 0.2}
    assert a.resistance == 0.95 and a.population_size == 50 and a.generation == 0 and a.num_params == 251
    b = anv1.BatchuStrategy(SHAPE, 1)
    assert b.config == {"population": 50, "mutation_probability": 0.15, "mutation_magnitude": 0.5, "swap_layer": 0,
                        "crossover": "intended", "init": "glorot_uniform", "init_scale": 1.0}
    assert b.resistance == pytest.approx(0.85) and b.shape == SHAPE


@pytest.mark.parametrize("make", STRATEGIES)
def test_config_rebuilds_the_same_strategy(make):
    s = make(seed=4)
    t = type(s)(s.shape, s.seed, **s.config)
    np.testing.assert_array_equal(run(s, 3).ask(), run(t, 3).ask())


@pytest.mark.parametrize("make", STRATEGIES)
def test_best_is_the_winner_of_the_last_generation(make):
    s = make()
    assert s.best is None
    pop = s.ask()
    f = fitness_of(pop)
    f[7] = f.max() + 1.0
    s.tell(f)
    assert s.best.index == 7 and s.best.fitness == f[7] and s.best.generation == 0
    np.testing.assert_array_equal(s.best.genome, pop[7])
    assert s.generation == 1


@pytest.mark.parametrize("make", STRATEGIES)
@pytest.mark.parametrize("fitness, error, needle", [
    (np.full(10, np.nan), ValueError, "fitness: the fitness of individual 0 is not finite"),
    (np.r_[np.zeros(9), np.inf], ValueError, "individual 9 is not finite"),
    (np.zeros(9), ValueError, "fitness: 9 fitness values for a population of 10"),
    (np.zeros((10, 1)), ValueError, "fitness must be a 1-D array"),
    (["a"] * 10, TypeError, "fitness"),
    (None, TypeError, "fitness"),
])
def test_bad_fitness_raises_and_leaves_the_strategy_unchanged(make, fitness, error, needle):
    s = run(make(), 2)
    state, best = s.state(), s.best.fitness
    with pytest.raises(error) as e:
        s.tell(fitness)
    assert needle in str(e.value)
    assert s.state() == state and s.generation == 2 and s.best.fitness == best


@pytest.mark.parametrize("make", STRATEGIES)
def test_tell_takes_lists_ints_and_float32(make):
    a, b = make(), make()
    f = fitness_of(a.ask())
    a.tell(f.tolist())
    b.tell(f)
    np.testing.assert_array_equal(a.ask(), b.ask())
    a.tell(np.arange(10, dtype=np.int64))
    b.tell(np.arange(10, dtype=np.float32))
    np.testing.assert_array_equal(a.ask(), b.ask())


@pytest.mark.parametrize("cls, kwargs, needle", [
    (anv1.Anv1Strategy, {"population": 1}, "population must be in 2..1000000, got 1"),
    (anv1.Anv1Strategy, {"population": 5, "royal_family": 5}, "royal_family must be in 0..4, got 5"),
    (anv1.Anv1Strategy, {"mutation_magnitude": -1}, "mutation_magnitude must be"),
    (anv1.Anv1Strategy, {"mutation_kind": "cauchy"}, "mutation_kind must be 'uniform' or 'gaussian'"),
    (anv1.Anv1Strategy, {"resistance_start": 1.5}, "resistance_start must be"),
    (anv1.Anv1Strategy, {"resistance_step": -0.1}, "resistance_step must be"),
    (anv1.Anv1Strategy, {"resistance_floor": 0.99}, "resistance_floor must be"),
    (anv1.Anv1Strategy, {"resistance_stagnation_low": 0.5}, "resistance_stagnation_low must be"),
    (anv1.Anv1Strategy, {"resistance_stagnation_high": float("nan")}, "resistance_stagnation_high must be"),
    (anv1.Anv1Strategy, {"resistance_metric": "median"}, "resistance_metric must be"),
    (anv1.Anv1Strategy, {"init": "zeros"}, "init must be"),
    (anv1.Anv1Strategy, {"init_scale": 0}, "init_scale must be"),
    # Finite, yet past what a float genome holds: the weights would be inf.
    (anv1.Anv1Strategy, {"init_scale": 1e308}, "init_scale must be in (0, 1000000], got 1e+308"),
    (anv1.Anv1Strategy, {"mutation_magnitude": 1e308}, "mutation_magnitude must be in [0, 1000000], got 1e+308"),
    (anv1.BatchuStrategy, {"mutation_magnitude": 1e308}, "mutation_magnitude must be in [0, 1000000], got 1e+308"),
    (anv1.BatchuStrategy, {"population": 0}, "population must be in 2..1000000, got 0"),
    (anv1.BatchuStrategy, {"mutation_probability": 2}, "mutation_probability must be"),
    (anv1.BatchuStrategy, {"swap_layer": 2}, "swap_layer must be in 0..1, got 2"),
    (anv1.BatchuStrategy, {"crossover": "both"}, "crossover must be 'intended' or 'aliased'"),
])
def test_bad_options_name_the_keyword_argument(cls, kwargs, needle):
    with pytest.raises(ValueError) as e:
        cls(SHAPE, 1, **kwargs)
    assert needle in str(e.value)
    assert "Config" not in str(e.value)  # the library's field names stay inside


def test_options_are_keyword_only():
    with pytest.raises(TypeError):
        anv1.Anv1Strategy(SHAPE, 1, 10)


@pytest.mark.parametrize("make", STRATEGIES)
def test_same_seed_same_run_other_seed_other_run(make):
    a, b, c = run(make(seed=5), 4), run(make(seed=5), 4), run(make(seed=6), 4)
    np.testing.assert_array_equal(a.ask(), b.ask())
    assert a.state() == b.state()
    assert not np.array_equal(a.ask(), c.ask())


@pytest.mark.parametrize("make", STRATEGIES)
def test_pickle_and_copy_continue_identically(make):
    s = run(make(seed=2, init_scale=2.0), 3)
    for t in (pickle.loads(pickle.dumps(s)), copy.copy(s), copy.deepcopy(s)):
        assert type(t) is type(s) and t.config == s.config and t.seed == s.seed and t.generation == 3
        assert t.best.fitness == s.best.fitness and t.best.index == s.best.index
        np.testing.assert_array_equal(t.best.genome, s.best.genome)
        run(t, 4)
    run(s, 4)
    for t in (pickle.loads(pickle.dumps(run(make(seed=2, init_scale=2.0), 3))),):
        run(t, 4)
        np.testing.assert_array_equal(t.ask(), s.ask())
        assert t.state() == s.state()


@pytest.mark.parametrize("make", STRATEGIES)
def test_unpickling_a_best_genome_of_another_length_raises(make):
    s = run(make(seed=2), 3)
    shape, seed, config, raw, best = s.__getstate__()
    bad = (shape, seed, config, raw, (best[0][:-1], best[1], best[2], best[3]))
    t = type(s).__new__(type(s))  # as pickle makes it: not yet initialised
    with pytest.raises(ValueError, match="the pickled best genome has"):
        t.__setstate__(bad)


def test_copies_are_independent():
    s = run(STRATEGIES[0](), 2)
    t = copy.copy(s)
    run(t, 1)
    assert s.generation == 2 and t.generation == 3


@pytest.mark.parametrize("make", STRATEGIES)
def test_state_restore_and_save_load(make, tmp_path):
    s = run(make(seed=3), 3)
    state = s.state()
    assert state[:8] == b"ANV1STAT"
    t = make(seed=99)
    t.restore(state)
    assert t.generation == 3 and t.best is None
    np.testing.assert_array_equal(t.ask(), s.ask())
    s.save(tmp_path / "s.state")
    u = make(seed=98)
    u.load(str(tmp_path / "s.state"))
    assert u.state() == state
    np.testing.assert_array_equal(run(u, 2).ask(), run(s, 2).ask())


def test_restore_refuses_another_strategy_and_leaves_it_unchanged():
    a = run(STRATEGIES[0](), 1)
    b = STRATEGIES[1]()
    before = b.state()
    with pytest.raises(anv1.FormatError, match="strategy 'anv1', not 'batchu'"):
        b.restore(a.state())
    with pytest.raises(ValueError):  # FormatError is a ValueError
        anv1.Anv1Strategy(SHAPE, 1, population=11).restore(a.state())
    with pytest.raises(anv1.FormatError, match="net"):
        anv1.Anv1Strategy(anv1.MlpShape([3, 5, 1]), 1, population=10).restore(a.state())
    assert b.state() == before


def test_load_errors_name_the_file(tmp_path):
    s = STRATEGIES[0]()
    missing = tmp_path / "missing.state"
    with pytest.raises(OSError, match="missing.state"):
        s.load(missing)
    junk = tmp_path / "junk.state"
    junk.write_bytes(b"hello, not a state")
    with pytest.raises(anv1.FormatError, match="junk.state"):
        s.load(junk)
    good = tmp_path / "good.state"
    run(STRATEGIES[0](), 1).save(good)
    damaged = tmp_path / "damaged.state"
    data = bytearray(good.read_bytes())
    data[40] ^= 0xFF
    damaged.write_bytes(bytes(data))
    with pytest.raises(anv1.FormatError, match="damaged.state"):
        s.load(damaged)
    assert s.generation == 0
    with pytest.raises(OSError):
        s.save(tmp_path / "no" / "such" / "dir" / "x.state")


def test_anv1_resistance_follows_the_schedule():
    # A constant fitness is stagnation every generation: the resistance drops by step, down to the floor.
    s = anv1.Anv1Strategy(SHAPE, 1, population=6, resistance_floor=0.8)
    seen = []
    for _ in range(6):
        seen.append(s.resistance)
        s.tell(np.ones(6))
    assert seen == pytest.approx([0.95, 0.95, 0.9, 0.85, 0.8, 0.8])


def test_anv1_keeps_the_winner():
    s = anv1.Anv1Strategy(SHAPE, 1, population=8)
    pop = s.ask()
    f = fitness_of(pop)
    s.tell(f)
    np.testing.assert_array_equal(s.ask()[0], pop[int(np.argmax(f))])


def test_help_explains():
    for obj in (anv1.MlpShape, anv1.Mlp, anv1.Anv1Strategy, anv1.BatchuStrategy, anv1.Rng, anv1.Winner,
                anv1.Anv1Strategy.ask, anv1.Anv1Strategy.tell, anv1.Anv1Strategy.load, anv1.flappy.evaluate):
        assert obj.__doc__ and len(obj.__doc__) > 20, obj
    assert "resistance_floor" in anv1.Anv1Strategy.__init__.__doc__


def test_stubs_describe_the_arrays():
    from pathlib import Path
    stub = (Path(anv1.__file__).parent / "_evolve.pyi").read_text()
    assert "def ask(self) -> Annotated[NDArray[numpy.float32], dict(shape=(None, None))]" in stub
    assert "def tell(self, fitness: numpy.typing.ArrayLike) -> None" in stub
    assert "resistance_stagnation_high: float = 0.1" in stub
    flappy_stub = (Path(anv1.__file__).parent / "_flappy.pyi").read_text()
    assert "def evaluate(population: numpy.typing.ArrayLike, shape: anv1._evolve.MlpShape" in flappy_stub
    assert (Path(anv1.__file__).parent / "py.typed").exists()
