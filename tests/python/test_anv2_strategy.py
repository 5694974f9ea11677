"""anv1.Anv2Strategy: ANv2's ask/tell API, its settings, its state and what it detects."""
from __future__ import annotations

import pickle

import numpy as np
import pytest

import anv1

SHAPE = anv1.MlpShape([3, 50, 1])
N = 10


def make(seed=1, **kw):
    return anv1.Anv2Strategy(SHAPE, seed, population=N, **kw)


def fitness_of(pop):
    """A deterministic stand-in task: higher for genomes near 0.3."""
    return -np.abs(pop - 0.3).sum(axis=1).astype(np.float64)


def run(strategy, generations):
    for _ in range(generations):
        strategy.tell(fitness_of(strategy.ask()))
    return strategy


def same_config(a: dict, b: dict) -> bool:
    """Config dicts compared value by value (`probes` is an array, which == cannot compare as a dict value)."""
    if a.keys() != b.keys():
        return False
    return all(np.array_equal(a[k], b[k]) if k == "probes" else a[k] == b[k] for k in a)


def test_ask_rows_are_individuals_and_tell_takes_one_fitness_per_row():
    s = make()
    pop = s.ask()
    assert pop.shape == (N, SHAPE.num_params) and pop.dtype == np.float32 and pop.flags.c_contiguous
    f = fitness_of(pop)
    s.tell(f)
    # A deterministic task has no noise: the Winner is the best row, kept unchanged in row 0, and the
    # other elites follow it, one measurement each.
    assert s.noise == 0.0 and s.generation == 1
    np.testing.assert_array_equal(s.ask()[0], pop[int(np.argmax(f))])
    assert [count for count, _ in s.elites] == [1, 1, 1]
    assert s.elites[0][1] == f.max()
    with pytest.raises(ValueError, match="fitness: 9 fitness values for a population of 10"):
        s.tell(np.zeros(N - 1))


def test_defaults_are_the_library_s():
    s = anv1.Anv2Strategy(SHAPE, 1)
    c = s.config
    # ANv1's keyword arguments, with Anv1Strategy's names and defaults ...
    base = anv1.Anv1Strategy(SHAPE, 1).config
    assert {k: c[k] for k in base} == base
    # ... then ANv2's (anv1::Anv2Config's fields); probes as the strategy drew them, (P, inputs).
    assert {k: v for k, v in c.items() if k not in base and k != "probes"} == {
        "reevaluation": True, "elite": 3, "confidence": 1.0, "hypermutation": True, "hyper_on_change": False, "change_drop": 0.3,
        "change_noise": 3.0, "stagnation_generations": 8, "hyper_generations": 3, "hyper_resistance": 0.5,
        "hyper_magnitude": 2.0, "immigrants": True, "random_immigrants": 6, "elite_immigrants": 1,
        "immigrant_share": 0.3, "immigrant_resistance": 0.5, "immigrant_magnitude": 4.0, "diversity": True,
        "random_probe_count": 32, "memory": True, "memory_size": 5}
    assert c["probes"].shape == (32, 3) and c["probes"].dtype == np.float32
    assert np.all(np.abs(c["probes"]) <= 1.0)
    assert s.population_size == 50 and s.resistance == 0.95 and s.magnitude == 0.5
    assert (s.last_event, s.changes, s.stagnations, s.hyper_left, s.elites) == ("none", 0, 0, 0, [])
    assert s.memory.shape == (0, SHAPE.num_params) and s.memory.dtype == np.float32


def test_same_seed_same_populations_other_seed_other_ones():
    a, b, c = run(make(seed=5), 4), run(make(seed=5), 4), run(make(seed=6), 4)
    np.testing.assert_array_equal(a.ask(), b.ask())
    assert a.state() == b.state()
    assert not np.array_equal(a.ask(), c.ask())


def test_state_restore_and_save_load_continue_identically(tmp_path):
    s = run(make(seed=3), 3)
    state = s.state()
    assert state[:8] == b"ANV1STAT"
    t = make(seed=99)
    t.restore(state)
    assert t.generation == 3 and t.best is None and t.elites == s.elites
    np.testing.assert_array_equal(t.ask(), s.ask())
    s.save(tmp_path / "s.state")
    u = make(seed=98)
    u.load(tmp_path / "s.state")
    assert u.state() == state
    run(s, 3)
    np.testing.assert_array_equal(run(t, 3).ask(), s.ask())
    np.testing.assert_array_equal(run(u, 3).ask(), s.ask())
    assert t.state() == u.state() == s.state()


def test_pickle_round_trip_continues_identically():
    s = run(make(seed=2, elite=2, probes=np.eye(3)), 3)
    t = pickle.loads(pickle.dumps(s))
    assert type(t) is anv1.Anv2Strategy and t.seed == 2 and t.generation == 3 and same_config(t.config, s.config)
    assert t.best.fitness == s.best.fitness and t.best.index == s.best.index and t.elites == s.elites
    np.testing.assert_array_equal(t.best.genome, s.best.genome)
    np.testing.assert_array_equal(run(t, 4).ask(), run(s, 4).ask())
    assert t.state() == s.state()


def test_config_rebuilds_the_same_strategy():
    probes = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, -0.5, 0.25], [0.0, 0.0, 1.0]])
    for s in (make(seed=4), make(seed=4, probes=probes, diversity=False, elite=4, memory_size=2)):
        t = anv1.Anv2Strategy(s.shape, s.seed, **s.config)
        assert same_config(t.config, s.config)
        np.testing.assert_array_equal(run(s, 3).ask(), run(t, 3).ask())
    # Rows are probe inputs: given probes come back as given (as float32).
    c = make(probes=probes).config["probes"]
    assert c.dtype == np.float32
    np.testing.assert_array_equal(c, probes.astype(np.float32))


@pytest.mark.parametrize("kwargs, needle", [
    ({"elite": 0}, "elite must be in 1..1000000, got 0"),
    ({"confidence": -1}, "confidence must be finite and >= 0, got -1"),
    ({"change_drop": 1.5}, "change_drop must be in [0, 1], got 1.5"),
    ({"change_noise": float("nan")}, "change_noise must be"),
    ({"stagnation_generations": -1}, "stagnation_generations must be in 0..1000000, got -1"),
    ({"hyper_generations": -1}, "hyper_generations must be"),
    ({"hyper_resistance": 2}, "hyper_resistance must be in [0, 1], got 2"),
    ({"hyper_magnitude": 0}, "hyper_magnitude must be in (0, 1000000], got 0"),
    ({"random_immigrants": -1}, "random_immigrants must be in 0..1000000, got -1"),
    ({"elite_immigrants": -1}, "elite_immigrants must be"),
    ({"immigrant_share": -0.1}, "immigrant_share must be"),
    ({"immigrant_resistance": 1.1}, "immigrant_resistance must be"),
    ({"immigrant_magnitude": 0}, "immigrant_magnitude must be"),
    ({"random_probe_count": 0}, "random_probe_count must be in 1..100000, got 0"),
    ({"memory_size": 0}, "memory_size must be in 1..1000000, got 0"),
    # ANv1's, named as Anv1Strategy names them
    ({"population": 1}, "population must be in 2..1000000, got 1"),
    ({"royal_family": N}, "royal_family must be in 0..9, got 10"),
    ({"resistance_start": 1.5}, "resistance_start must be"),
    ({"mutation_kind": "cauchy"}, "mutation_kind must be 'uniform' or 'gaussian'"),
    ({"init_scale": 0}, "init_scale must be"),
])
def test_bad_options_name_the_keyword_argument(kwargs, needle):
    kwargs = {"population": N, **kwargs}
    with pytest.raises(ValueError) as e:
        anv1.Anv2Strategy(SHAPE, 1, **kwargs)
    assert needle in str(e.value)
    assert "Config" not in str(e.value)  # the library's field names stay inside


@pytest.mark.parametrize("probes, error, needle", [
    (np.zeros((4, 5)), ValueError, "probes has shape (4, 5), expected 3 net inputs in dimension 1"),
    # (inputs, P), the C++ layout, is the wrong way round: rows are probe inputs
    (np.zeros((3, 4)), ValueError, "probes has shape (3, 4), expected 3 net inputs in dimension 1"),
    (np.zeros(3), ValueError, "probes must be a 2-D array (P, inputs)"),
    (np.zeros((0, 3)), ValueError, "probes must hold at least one probe input"),
    ([["a", "b", "c"]], TypeError, "probes must be an array of real numbers"),
])
def test_bad_probes_name_probes(probes, error, needle):
    with pytest.raises(error) as e:
        make(probes=probes)
    assert needle in str(e.value)


def test_a_change_hypermutates_with_hyper_on_change():
    s = make(hyper_on_change=True)
    for _ in range(3):
        s.tell(1000.0 + fitness_of(s.ask()))
    s.tell(np.zeros(N))
    assert s.last_event == "change"
    assert s.hyper_left == 3 and s.magnitude == 0.5 * 2.0 and s.resistance == 0.5


def test_a_change_is_detected():
    s = make()
    for _ in range(3):  # a world where every genome scores about 1000
        s.tell(1000.0 + fitness_of(s.ask()))
        assert s.last_event == "none"
    assert s.changes == 0 and s.memory.shape == (0, SHAPE.num_params)
    winner = s.ask()[0].copy()
    s.tell(np.zeros(N))  # the world changes: the elites, measured again, score 0
    assert s.last_event == "change" and s.changes == 1 and s.stagnations == 0
    assert s.hyper_left == 0 and s.magnitude == 0.5  # by default a change brings immigrants, not hypermutation
    np.testing.assert_array_equal(s.memory, winner[None, :])  # the old world's Winner, remembered
    s.tell(np.zeros(N))
    assert s.last_event == "none" and s.changes == 1


def test_stagnation_is_detected():
    s = make(stagnation_generations=2)
    events = []
    for _ in range(3):
        s.tell(np.ones(N))  # nothing ever gets better
        events.append(s.last_event)
    assert events == ["none", "none", "stagnation"]
    assert s.stagnations == 1 and s.changes == 0 and s.hyper_left == 3


def test_restore_of_an_anv1_state_raises_format_error_and_leaves_it_unchanged():
    a = run(anv1.Anv1Strategy(SHAPE, 1, population=N), 1)
    s = run(make(), 1)
    before = s.state()
    with pytest.raises(anv1.FormatError, match="strategy 'anv1', not 'anv2'"):
        s.restore(a.state())
    with pytest.raises(anv1.FormatError, match="strategy 'anv2', not 'anv1'"):
        anv1.Anv1Strategy(SHAPE, 1, population=N).restore(before)
    assert s.state() == before


def test_help_and_stubs_describe_it():
    assert "Anv2Strategy" in anv1.__all__
    assert "hyper_resistance" in anv1.Anv2Strategy.__init__.__doc__
    assert "resistance_floor" in anv1.Anv2Strategy.__init__.__doc__
    from pathlib import Path
    stub = (Path(anv1.__file__).parent / "_evolve.pyi").read_text()
    assert "class Anv2Strategy:" in stub
    assert "probes: numpy.typing.ArrayLike | None = None" in stub
    assert "def elites(self) -> list[tuple[int, float]]" in stub
