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
    # increase 16 with target 1/5: success rate p multiplies the magnitude by 16 ** ((p - 0.2) / 0.8) =
    # 2 ** (5p - 1): p = 0 halves, p = 1 multiplies by 16.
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


def beating(k):
    # 6 individuals: the kept Winner (slot 0) scores 1, the first k of its 5 offspring 2: rate k / 5.
    return np.array([1.0] + [2.0] * k + [0.0] * (5 - k))


def test_the_schedule_by_hand():
    s = adaptive(population=6)
    # told:        gen 0   5 of 5 beat slot 0   0 of 5   all tie   2 of 5   5 of 5 (128, clamped)
    # factor:      -       16                   1/2      1/2       2        16
    # magnitude:   1       16                   8        4         8        64
    s.tell(beating(5))
    assert s.magnitude == 1.0
    s.tell(beating(5))
    assert s.magnitude == pytest.approx(16.0)
    s.tell(beating(0))
    assert s.magnitude == pytest.approx(8.0)
    s.tell(np.ones(6))
    assert s.magnitude == pytest.approx(4.0)
    s.tell(beating(2))
    assert s.magnitude == pytest.approx(8.0)
    s.tell(beating(5))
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
    s.tell(np.array([0.0, 1.0, 1.0, 1.0]))  # all 3 offspring beat the kept Winner: 16
    assert s.magnitude == 16.0
    for t in (pickle.loads(pickle.dumps(s)), copy.copy(s), copy.deepcopy(s)):
        assert t.magnitude == 16.0 and t.config == s.config
        t.tell(winner_at(0))  # none did: 8
        assert t.magnitude == pytest.approx(8.0)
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
