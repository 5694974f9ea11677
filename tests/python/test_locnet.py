"""anv1.LocNet on numpy images."""
import os
import threading

import gymnasium
import numpy as np
import pytest

import anv1


@pytest.fixture(scope="module")
def net():
    return anv1.LocNet()


@pytest.fixture(scope="module")
def frames():
    """Frames the env renders with their ground-truth cells: every start, the head turned both ways so
    that the object crosses the columns."""
    env = gymnasium.make("anv1/HeadCentering-v0")
    images, cells, us = [], [], []
    for seed in range(6):
        for start in ("left", "center", "right"):
            obs, info = env.reset(seed=seed, options={"start": start})
            for action in (0, 2, 2):
                images.append(obs)
                cells.append(info["cell_index"])
                us.append(info["u"])
                obs, _, _, _, info = env.step(action)
    env.close()
    return np.array(images), np.array(cells), np.array(us)


def test_default_model_is_the_one_shipped_in_the_package(net):
    assert anv1.LocNet is anv1._locnet.LocNet
    shipped = os.path.join(os.path.dirname(anv1.__file__), "models", "locnet.json")
    assert os.path.samefile(net.card_path, shipped)
    assert net.input_size == (64, 64)


def test_classify_matches_the_ground_truth_on_most_frames(net, frames):
    images, cells, us = frames
    assert len(set(cells.tolist())) >= 3  # several cells, not one repeated
    predicted = np.array([net.classify(im).cell_index for im in images])
    right = predicted == cells
    # Measured: 50 of these 54 frames. The misses are objects whose centre has just left the image
    # (u ~ 1.04-1.1, truth 'none') while part of them is still in view, which LocNet calls 'right'.
    # Asserted: >= 90% overall, and >= 97% where the centre is well inside the image.
    assert right.mean() >= 0.9, (right.mean(), predicted, cells)
    inside = (us > 0.05) & (us < 0.95)
    assert inside.sum() >= 30 and right[inside].mean() >= 0.97, (right[inside].mean(), predicted, cells)


def test_prediction_is_a_distribution_and_its_argmax(net, frames):
    p = net.classify(frames[0][0])
    assert p.probs.shape == (10,) and p.probs.dtype == np.float32
    assert float(p.probs.sum()) == pytest.approx(1.0, abs=1e-5)
    assert np.all(p.probs >= 0)
    assert p.cell_index == int(np.argmax(p.probs)) and p.cell == anv1._locnet.CELL_NAMES[p.cell_index]
    assert p.confidence == p.probs[p.cell_index]


def test_batch_equals_one_by_one(net, frames):
    images = frames[0][:7]
    probs, cells = net.classify_batch(images)
    assert probs.shape == (7, 10) and probs.dtype == np.float32 and cells.dtype == np.int64
    for i, im in enumerate(images):
        np.testing.assert_allclose(probs[i], net.classify(im).probs, atol=1e-5)
        assert cells[i] == net.classify(im).cell_index
    empty_probs, empty_cells = net.classify_batch(np.zeros((0, 64, 64, 3), np.uint8))
    assert empty_probs.shape == (0, 10) and empty_cells.shape == (0,)


def test_strided_and_other_sized_images(net, frames):
    im = frames[0][0]
    mirrored = im[:, ::-1]  # a negative-stride view
    np.testing.assert_allclose(net.classify(mirrored).probs, net.classify(np.ascontiguousarray(mirrored)).probs)
    big = np.repeat(np.repeat(im, 2, axis=0), 2, axis=1)  # an exact 2x upscale area-averages back
    np.testing.assert_allclose(net.classify(big).probs, net.classify(im).probs, atol=1e-5)


def test_wrong_images_raise_errors_naming_the_argument(net):
    with pytest.raises(TypeError, match="image.*uint8"):
        net.classify(np.zeros((64, 64, 3), np.float32))
    with pytest.raises(TypeError, match="image"):
        net.classify([[0, 0, 0]])
    for shape in ((64, 64), (64, 64, 4), (1, 64, 64, 3), (0, 64, 3)):
        with pytest.raises(ValueError, match="image must be"):
            net.classify(np.zeros(shape, np.uint8))
    with pytest.raises(ValueError, match="images must be"):
        net.classify_batch(np.zeros((64, 64, 3), np.uint8))
    with pytest.raises(TypeError, match="images"):
        net.classify_batch(np.zeros((2, 64, 64, 3), np.int16))
    with pytest.raises(FileNotFoundError, match="card"):
        anv1.LocNet("/nonexistent/locnet.json")
    with pytest.raises(ValueError, match="threads"):
        anv1.LocNet(threads=-1)


def test_one_instance_shared_by_threads_gives_the_single_thread_results(net, frames):
    """classify() runs without the GIL and a LocNet is not thread-safe: the instance serialises callers."""
    images = frames[0][:12]
    expected = [net.classify(im).probs for im in images]
    results = {}

    def work(k):
        results[k] = [net.classify(im).probs for im in images]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(3):
        np.testing.assert_array_equal(np.array(results[k]), np.array(expected))


def test_stub_types_the_numpy_arguments():
    import ast

    stub = open(os.path.join(os.path.dirname(anv1.__file__), "_locnet.pyi")).read()
    ast.parse(stub)
    assert "def classify(self, image: numpy.typing.NDArray[numpy.uint8]) -> Prediction:" in stub
    assert "def probs(self) -> Annotated[NDArray[numpy.float32]" in stub
    assert "Loads the model card" in stub  # docstrings travel into the stub


def test_a_card_nested_past_the_bound_raises_instead_of_crashing(tmp_path):
    """A model card whose classes[0] nests 100,000 lists: a RuntimeError naming the depth (it used to take
    the interpreter down while the message printed the value)."""
    shipped = os.path.join(os.path.dirname(anv1.__file__), "models", "locnet.json")
    text = open(shipped).read()
    card = tmp_path / "locnet.json"
    card.write_text(text.replace('"top-left"', "[" * 100000 + "]" * 100000, 1))
    with pytest.raises(RuntimeError, match="nests arrays or objects 100002 levels deep"):
        anv1.LocNet(str(card), verify_sha256=False)
