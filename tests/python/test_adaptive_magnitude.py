"""Anv1Strategy's adaptive mutation magnitude (magnitude_adaptation='one_fifth'): the keywords, the
schedule by hand, the `magnitude` property, state and pickling."""
from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest

import anv1

SHAPE = anv1.MlpShape([2, 3, 1])


def winner_at(w, n=4):
    f = np.zeros(n)
    f[w] = 1.0
    return f


def adaptive(**kw):
    # increase 16 with target 1/5: a failure halves the magnitude (16 ** -0.25), so every value is exact.
    args = dict(population=4, royal_family=1, mutation_magnitude=1.0, magnitude_adaptation="one_fifth",
                magnitude_min=1 / 64, magnitude_max=64.0, magnitude_increase=16.0, magnitude_target=0.2)
    args.update(kw)
    return anv1.Anv1Strategy(SHAPE, 5, **args)


def test_off_by_default_with_the_library_s_defaults():
    s = anv1.Anv1Strategy(SHAPE, 1)
    assert s.config["magnitude_adaptation"] == "off"
    assert s.config["magnitude_increase"] == pytest.approx(math.exp(1 / 3))
    assert s.config["magnitude_target"] == 0.2
    for _ in range(3):
        s.tell(np.arange(50, dtype=float))
    assert s.magnitude == 0.5
    assert "magnitude_adaptation" in anv1.Anv1Strategy.__init__.__doc__
    assert "magnitude" in dir(s)


def test_the_schedule_by_hand():
    s = adaptive()
    # told:        gen 0 (no kept Winner)  offspring wins  kept Winner wins  tie with the kept one  offspring
    # magnitude:   1                       16              8                 4                      64
    s.tell(winner_at(2))
    assert s.magnitude == 1.0
    s.tell(winner_at(3))
    assert s.magnitude == 16.0
    s.tell(winner_at(0))
    assert s.magnitude == 8.0
    s.tell(np.array([1.0, 0.0, 0.0, 1.0]))
    assert s.magnitude == 4.0
    s.tell(winner_at(1))
    assert s.magnitude == 64.0
    s.tell(winner_at(1))  # 1024, clamped to magnitude_max
    assert s.magnitude == 64.0


@pytest.mark.parametrize("kwargs, needle", [
    ({"magnitude_min": 0.0}, "magnitude_min must be finite and > 0"),
    ({"magnitude_max": 1e-3}, "magnitude_max must be in"),
    ({"magnitude_increase": 0.5}, "magnitude_increase must be finite and > 1"),
    ({"magnitude_target": 1.0}, "magnitude_target must be in (0, 1)"),
    ({"mutation_magnitude": 100.0}, "mutation_magnitude must be in [0.015625, 64]"),
    ({"magnitude_adaptation": "sometimes"}, "magnitude_adaptation must be 'off' or 'one_fifth'"),
])
def test_bad_values_name_the_keyword(kwargs, needle):
    with pytest.raises(ValueError) as e:
        adaptive(**kwargs)
    assert needle in str(e.value)


def test_state_pickle_and_copy_keep_the_magnitude():
    s = adaptive()
    s.tell(winner_at(0))
    s.tell(winner_at(2))
    assert s.magnitude == 16.0
    for t in (pickle.loads(pickle.dumps(s)), copy.copy(s), copy.deepcopy(s)):
        assert t.magnitude == 16.0 and t.config == s.config
        t.tell(winner_at(0))
        assert t.magnitude == 8.0
    u = adaptive()
    u.restore(s.state())
    assert u.magnitude == 16.0
    np.testing.assert_array_equal(u.ask(), s.ask())
    # Bounds that exclude the saved magnitude refuse the state and change nothing.
    narrow = adaptive(magnitude_max=8.0)
    with pytest.raises(ValueError, match="mutation magnitude 16 outside"):
        narrow.restore(s.state())
    assert narrow.magnitude == 1.0 and narrow.generation == 0


def test_a_resumed_adaptive_run_continues_identically():
    def fitness(pop):
        return -np.square(pop - 0.3).sum(axis=1)

    a = anv1.Anv1Strategy(SHAPE, 3, population=10, mutation_magnitude=0.5, magnitude_adaptation="one_fifth",
                          magnitude_min=0.01, magnitude_max=5.0)
    b = anv1.Anv1Strategy(SHAPE, 3, **a.config)
    seen = []
    for _ in range(10):
        a.tell(fitness(a.ask()))
        seen.append(a.magnitude)
    for _ in range(4):
        b.tell(fitness(b.ask()))
    c = pickle.loads(pickle.dumps(b))
    for _ in range(6):
        c.tell(fitness(c.ask()))
    assert c.magnitude == a.magnitude and c.state() == a.state()
    np.testing.assert_array_equal(c.ask(), a.ask())
    assert len(set(seen)) > 1  # the rule did move the magnitude
