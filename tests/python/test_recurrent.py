"""anv1.RecurrentMlp and MlpShape's memory: rows are lanes, state per lane, reset per episode."""
import pickle
from pathlib import Path

import numpy as np
import pytest

import anv1


def golden_shape():
    return anv1.MlpShape([2, 3, 1], "tanh", "linear", recurrent=True, history=1)


def golden_genome():
    return np.array([((i * 37) % 17) / 8.0 - 1.0 for i in range(28)], dtype=np.float32)


def reference_steps(genome, inputs):
    """The layout of mlp.hpp in float64 numpy: W_0 (3 x 7) column-major over [x_t, x_{t-1}, h_{t-1}]."""
    w0 = genome[:21].reshape(7, 3).T.astype(np.float64)
    b0, w1, b1 = genome[21:24], genome[24:27], genome[27]
    prev, h, out = np.zeros(2), np.zeros(3), []
    for x in inputs:
        h = np.tanh(w0 @ np.concatenate([x, prev, h]) + b0)
        out.append(float(w1 @ h + b1))
        prev = x
    return out


def test_shape_memory_properties_and_layout():
    s = golden_shape()
    assert (s.recurrent, s.history, s.num_params, s.state_size, s.layer_inputs(0)) == (True, 1, 28, 5, 7)
    assert s.describe() == "2-3-1 tanh/linear recurrent history 1"
    assert repr(s) == "MlpShape([2, 3, 1], hidden='tanh', output='linear', recurrent=True, history=1)"
    assert s != anv1.MlpShape([2, 3, 1], "tanh", "linear")
    assert hash(s) != hash(anv1.MlpShape([2, 3, 1], "tanh", "linear"))
    assert pickle.loads(pickle.dumps(s)) == s


def test_bad_memory_names_the_argument():
    with pytest.raises(ValueError, match="recurrent"):
        anv1.MlpShape([3, 1], recurrent=True)
    with pytest.raises(ValueError, match="history"):
        anv1.MlpShape([3, 4, 1], history=17)


def test_mlp_refuses_a_shape_with_memory():
    with pytest.raises(ValueError, match="RecurrentMlp"):
        anv1.Mlp(golden_shape())


def test_steps_match_an_independent_reference():
    inputs = [np.array([1.0, 0.0]), np.array([0.5, -1.0]), np.array([0.0, 0.0]), np.array([-1.0, 2.0])]
    net = anv1.RecurrentMlp(golden_shape())
    got = [float(net.step(golden_genome(), x)[0]) for x in inputs]
    np.testing.assert_allclose(got, reference_steps(golden_genome(), inputs), atol=2e-5)
    np.testing.assert_allclose(got, [0.623118, 0.392239, 0.102158, 0.159361], atol=2e-5)


def test_state_carries_and_reset_forgets():
    g = golden_genome()
    net = anv1.RecurrentMlp(golden_shape())
    first = net.step(g, [0, 0])
    second = net.step(g, [0, 0])
    assert first.shape == (1,) and first.dtype == np.float32
    assert second[0] != first[0]  # the same input after a past answers differently
    net.reset()
    assert np.all(net.state == 0)
    assert net.step(g, [0, 0])[0] == first[0]


def test_rows_are_lanes_each_with_its_own_past():
    shape = golden_shape()
    pop = anv1.random_population(shape, 3, anv1.Rng(4))
    batch = anv1.RecurrentMlp(shape, lanes=3)
    alone = [anv1.RecurrentMlp(shape) for _ in range(3)]
    rng = np.random.default_rng(0)
    for t in range(4):
        x = rng.normal(size=(3, 2)).astype(np.float32)
        if t == 2:
            batch.reset(1)
            alone[1].reset()
        y = batch.step(pop, x)
        assert y.shape == (3, 1)
        for k in range(3):
            assert y[k, 0] == alone[k].step(pop[k], x[k])[0]
    assert batch.state.shape == (3, 5)
    shared = anv1.RecurrentMlp(shape, lanes=2).step(pop[0], np.ones((2, 2)))
    assert shared[0, 0] == shared[1, 0]


def test_wrong_arrays_raise_python_errors():
    net = anv1.RecurrentMlp(golden_shape(), lanes=2)
    g = golden_genome()
    with pytest.raises(ValueError, match="inputs"):
        net.step(g, np.zeros((3, 2)))
    with pytest.raises(ValueError, match="inputs"):
        net.step(g, np.zeros(2))  # a 1-D input is for a one-lane net
    with pytest.raises(ValueError, match="genomes"):
        net.step(np.zeros(5), np.zeros((2, 2)))
    with pytest.raises(IndexError):
        net.reset(2)
    with pytest.raises(ValueError):
        anv1.RecurrentMlp(golden_shape(), lanes=0)


def test_a_feedforward_shape_steps_as_mlp_forwards():
    shape = anv1.MlpShape([3, 5, 2], "tanh", "linear")
    g = anv1.random_genome(shape, anv1.Rng(1))
    x = np.arange(12, dtype=np.float32).reshape(4, 3) / 10
    np.testing.assert_array_equal(anv1.RecurrentMlp(shape, lanes=4).step(g, x), anv1.Mlp(shape).forward(g, x))


def test_strategies_evolve_recurrent_genomes():
    # ANv2's operators act on the recurrent weights as on any others: the population has the wide first layer.
    es = anv1.Anv2Strategy(golden_shape(), seed=1, population=10)
    assert es.ask().shape == (10, 28)
    es.tell(np.arange(10, dtype=np.float64))
    assert es.ask().shape == (10, 28)


def test_stub_lists_the_recurrent_net():
    stub = (Path(anv1.__file__).parent / "_evolve.pyi").read_text()
    assert "class RecurrentMlp" in stub
    assert "def step(self, genomes: numpy.typing.ArrayLike, inputs: numpy.typing.ArrayLike)" in stub
    assert "recurrent: bool = False, history: int = 0" in stub
