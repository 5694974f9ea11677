"""The genetic operators: hand-computed cases, the C++ draw order replayed on anv1.Rng, and the
strategies' own breeding rebuilt from the operators (the same numbers as the C++ strategies)."""
from __future__ import annotations

import math

import numpy as np
import pytest

import anv1

SMALL = anv1.MlpShape([2, 2, 1])  # W0 [0:4], b0 [4:6], W1 [6:8], b1 [8]


def test_checkered_crossover_by_hand():
    a, b = np.arange(5, dtype=np.float32), np.arange(10, 15, dtype=np.float32)
    c1, c2 = anv1.checkered_crossover(a, b)
    np.testing.assert_array_equal(c1, [0, 11, 2, 13, 4])
    np.testing.assert_array_equal(c2, [10, 1, 12, 3, 14])
    np.testing.assert_array_equal(a, np.arange(5))  # inputs unchanged
    assert c1.dtype == np.float32
    with pytest.raises(ValueError, match="a and b differ in length"):
        anv1.checkered_crossover(a, b[:4])
    with pytest.raises(ValueError, match="b must be a 1-D array"):
        anv1.checkered_crossover(a, b.reshape(1, 5))


def test_layer_swap_crossover_by_hand():
    a, b = np.arange(9, dtype=np.float32), -np.arange(1, 10, dtype=np.float32)
    c1, c2 = anv1.layer_swap_crossover(SMALL, a, b)
    np.testing.assert_array_equal(c1, np.r_[b[0:4], a[4:9]])
    np.testing.assert_array_equal(c2, np.r_[a[0:4], b[4:9]])
    c1, c2 = anv1.layer_swap_crossover(SMALL, a, b, layer=1, mode="aliased")
    np.testing.assert_array_equal(c1, np.r_[a[0:6], b[6:8], a[8]])
    np.testing.assert_array_equal(c2, b)
    with pytest.raises(ValueError, match="layer must be in 0..1, got 2"):
        anv1.layer_swap_crossover(SMALL, a, b, layer=2)
    with pytest.raises(ValueError, match="mode must be"):
        anv1.layer_swap_crossover(SMALL, a, b, mode="x")
    with pytest.raises(ValueError, match="b has 8 parameters"):
        anv1.layer_swap_crossover(SMALL, a, b[:8])


# The C++ draw order, replayed on anv1.Rng (operators.hpp documents it).

def replay_mutate(g, p, m, rng, kind="uniform"):
    g = np.array(g, dtype=np.float32)
    for i in range(g.size):
        if not rng.bernoulli(p):
            continue
        d = rng.uniform(-m, m) if kind == "uniform" else m * rng.normal()
        g[i] = np.float32(g[i]) + np.float32(d)
    return g


def replay_mutate_rows(shape, g, p, m, rng):
    g = np.array(g, dtype=np.float32)
    for l in range(shape.num_layers):
        n_in, n_out = shape.sizes[l], shape.sizes[l + 1]
        for j in range(n_in):
            if rng.bernoulli(p):
                start = shape.weight_offset(l) + j * n_out
                g[start:start + n_out] += np.float32(rng.uniform(-m, m))
        for k in range(n_out):
            if rng.bernoulli(p):
                g[shape.bias_offset(l) + k] += np.float32(rng.uniform(-m, m))
    return g


def replay_random_genome(shape, rng, init="uniform", scale=1.0):
    g = np.zeros(shape.num_params, np.float32)
    for l in range(shape.num_layers):
        n_in, n_out = shape.sizes[l], shape.sizes[l + 1]
        limit = math.sqrt(6.0 / (n_in + n_out)) if init == "glorot_uniform" else scale
        w0 = shape.weight_offset(l)
        for i in range(shape.weight_count(l)):
            g[w0 + i] = rng.uniform(-limit, limit)
        if init == "uniform":
            for k in range(n_out):
                g[shape.bias_offset(l) + k] = rng.uniform(-limit, limit)
    return g


def replay_roulette(f, rng):
    lo = min(0.0, min(f))
    total = 0.0
    for x in f:
        total += x - lo
    if not total > 0.0:
        return rng.below(len(f))
    x = rng.uniform() * total
    for i, v in enumerate(f):
        x -= v - lo
        if x < 0.0:
            return i
    return max(i for i, v in enumerate(f) if v - lo > 0.0)


@pytest.mark.parametrize("kind", ["uniform", "gaussian"])
def test_mutate_replays_the_cxx_draws(kind):
    g = np.linspace(-1, 1, 251).astype(np.float32)
    got = anv1.mutate(g, 0.3, 0.7, anv1.Rng(11), kind=kind)
    want = replay_mutate(g, 0.3, 0.7, anv1.Rng(11), kind)
    np.testing.assert_array_equal(got, want)
    changed = np.flatnonzero(got != g)
    assert 40 < changed.size < 120  # about 30% of 251
    if kind == "uniform":
        assert np.all(np.abs(got - g) <= 0.7 + 1e-6)
    np.testing.assert_array_equal(g, np.linspace(-1, 1, 251).astype(np.float32))  # input unchanged


def test_mutate_edges_and_errors():
    g = np.ones(10, np.float32)
    np.testing.assert_array_equal(anv1.mutate(g, 0.0, 1.0, anv1.Rng(1)), g)
    assert np.all(anv1.mutate(g, 1.0, 1.0, anv1.Rng(1)) != g)
    rng = anv1.Rng(1)
    anv1.mutate(g, 1.0, 1.0, rng)
    assert rng.state != anv1.Rng(1).state  # the generator advanced
    with pytest.raises(ValueError, match="probability must be in"):
        anv1.mutate(g, 1.5, 1.0, anv1.Rng(1))
    with pytest.raises(ValueError, match="magnitude must be"):
        anv1.mutate(g, 0.5, float("inf"), anv1.Rng(1))
    with pytest.raises(ValueError, match="kind must be"):
        anv1.mutate(g, 0.5, 1.0, anv1.Rng(1), kind="cauchy")
    with pytest.raises(TypeError, match="genome"):
        anv1.mutate(["x"] * 3, 0.5, 1.0, anv1.Rng(1))


def test_mutate_rows_replays_the_cxx_draws_and_moves_whole_rows():
    shape = anv1.MlpShape([3, 7, 1])
    g = np.zeros(shape.num_params, np.float32)
    got = anv1.mutate_rows(shape, g, 0.5, 0.5, anv1.Rng(4))
    np.testing.assert_array_equal(got, replay_mutate_rows(shape, g, 0.5, 0.5, anv1.Rng(4)))
    rows = got[:21].reshape(3, 7)  # W0's rows: the 7 weights leaving each input move together
    for r in rows:
        assert np.all(r == r[0])
    with pytest.raises(ValueError, match="genome has 35 parameters"):
        anv1.mutate_rows(shape, g[:35], 0.5, 0.5, anv1.Rng(4))


@pytest.mark.parametrize("init, scale", [("uniform", 1.0), ("uniform", 30.0), ("glorot_uniform", 1.0)])
def test_random_genome_and_population_replay_the_cxx_draws(init, scale):
    shape = anv1.MlpShape([3, 7, 2])
    g = anv1.random_genome(shape, anv1.Rng(8), init=init, scale=scale)
    np.testing.assert_array_equal(g, replay_random_genome(shape, anv1.Rng(8), init, scale))
    pop = anv1.random_population(shape, 4, anv1.Rng(8), init=init, scale=scale)
    assert pop.shape == (4, shape.num_params) and pop.dtype == np.float32
    rng = anv1.Rng(8)
    for i in range(4):
        np.testing.assert_array_equal(pop[i], replay_random_genome(shape, rng, init, scale))
    if init == "glorot_uniform":
        assert np.all(g[shape.bias_offset(0):shape.bias_offset(0) + 7] == 0)
        assert np.all(np.abs(g[:21]) <= math.sqrt(6 / 10))
    else:
        assert np.all(np.abs(g) <= scale) and np.abs(g).max() > 0.5 * scale


def test_random_genome_errors():
    with pytest.raises(ValueError, match="scale must be"):
        anv1.random_genome(SMALL, anv1.Rng(1), scale=0)
    with pytest.raises(ValueError, match="init must be"):
        anv1.random_genome(SMALL, anv1.Rng(1), init="zeros")
    with pytest.raises(ValueError, match="n must be >= 1"):
        anv1.random_population(SMALL, 0, anv1.Rng(1))


def test_roulette_select_replays_the_cxx_draws():
    f = [3.0, -1.0, 0.5, 10.0, 2.0]
    a, b = anv1.Rng(5), anv1.Rng(5)
    picks = [anv1.roulette_select(f, a) for _ in range(200)]
    assert picks == [replay_roulette(f, b) for _ in range(200)]
    assert 1 not in picks  # the lowest is shifted to 0: never drawn
    assert picks.count(3) > picks.count(0)
    a, b = anv1.Rng(6), anv1.Rng(6)
    assert [anv1.roulette_select([0.0] * 4, a) for _ in range(20)] == [b.below(4) for _ in range(20)]
    with pytest.raises(ValueError, match="fitness must not be empty"):
        anv1.roulette_select([], anv1.Rng(1))
    with pytest.raises(ValueError, match="not finite"):
        anv1.roulette_select([1.0, float("nan")], anv1.Rng(1))


def test_winner_index_ties_go_to_the_lowest():
    assert anv1.winner_index([1, 5, 5, 2]) == 1
    assert anv1.winner_index(np.array([-3.0])) == 0
    with pytest.raises(ValueError):
        anv1.winner_index([])


def test_rng_is_the_library_s_and_pickles():
    import copy
    import pickle
    r = anv1.Rng(42)
    first = [r.next() for _ in range(3)]
    s = anv1.Rng(42)
    assert [s.next() for _ in range(3)] == first
    u = r.uniform(2.0, 3.0)
    assert 2.0 <= u < 3.0
    t = pickle.loads(pickle.dumps(r))
    c = copy.copy(r)
    assert t.state == r.state and c.next() == t.next() == r.next()
    with pytest.raises(ValueError, match="n must be >= 1"):
        r.below(0)


# The strategies' breeding, rebuilt from the operators: the same numbers as the C++ strategies.

def test_anv1_generation_rebuilt_from_operators():
    shape, n, k, m = anv1.MlpShape([3, 6, 1]), 9, 3, 0.8
    s = anv1.Anv1Strategy(shape, 21, population=n, royal_family=k, mutation_magnitude=m, init_scale=2.0)
    rng = anv1.Rng(anv1.derive_seed(21, [0x5eed]))
    pop = anv1.random_population(shape, n, rng, init="uniform", scale=2.0)
    np.testing.assert_array_equal(s.ask(), pop)
    f = np.random.default_rng(0).uniform(0, 100, n)
    f[4] = f[2]  # a tie among the partners: the stable sort keeps index order
    s.tell(f)
    p = 1.0 - 0.95  # the first generation leaves the resistance at its start
    w = anv1.winner_index(f)
    partners = sorted((i for i in range(n) if i != w), key=lambda i: -f[i])
    want = [pop[w]] + [anv1.mutate(pop[w], p, m, rng) for _ in range(k)]
    for j, partner in enumerate(partners[:n - 1 - k]):
        child = anv1.checkered_crossover(pop[w], pop[partner])[j % 2]
        want.append(anv1.mutate(child, p, m, rng))
    np.testing.assert_array_equal(s.ask(), np.array(want))


@pytest.mark.parametrize("mode", ["intended", "aliased"])
def test_batchu_generation_rebuilt_from_operators(mode):
    shape, n, prob, m = anv1.MlpShape([3, 5, 1]), 7, 0.3, 0.5
    s = anv1.BatchuStrategy(shape, 8, population=n, mutation_probability=prob, crossover=mode)
    rng = anv1.Rng(anv1.derive_seed(8, [0x5eed]))
    pop = anv1.random_population(shape, n, rng, init="glorot_uniform")
    np.testing.assert_array_equal(s.ask(), pop)
    f = np.random.default_rng(1).uniform(-5, 50, n)
    s.tell(f)
    off, cnt = shape.weight_offset(0), shape.weight_count(0)
    want = []
    for slot in range(0, n, 2):
        a, b = anv1.roulette_select(f, rng), anv1.roulette_select(f, rng)
        c1, c2 = anv1.layer_swap_crossover(shape, pop[a], pop[b], 0, mode)
        c1 = anv1.mutate_rows(shape, c1, prob, m, rng)
        if mode == "aliased":
            c2[off:off + cnt] = c1[off:off + cnt]
        c2 = anv1.mutate_rows(shape, c2, prob, m, rng)
        if mode == "aliased":
            c1[off:off + cnt] = c2[off:off + cnt]
        want += [c1, c2]
    np.testing.assert_array_equal(s.ask(), np.array(want[:n]))
