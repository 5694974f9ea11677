"""tools/locnet/train.py's "none" prior shift (calibrate_none): it picks the grid bias that is most
accurate on the calibration set (ties: the smallest) and folds it into the last layer's bias only."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

torch = pytest.importorskip("torch")
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools" / "locnet"))
import locnet_model  # noqa: E402
import train  # noqa: E402


def net_with_logits(none_margin: float):
    """A LocNet whose output ignores the image: every logit 0 except class 3 at `none_margin`, so an
    image is called "left" unless the none logit gains more than that margin."""
    net = locnet_model.LocNet(width=0.125, input_size=32, fc=8)
    with torch.no_grad():
        for p in net.parameters():
            p.zero_()
        net.classifier[-1].bias[3] = none_margin
    return net


def images(n: int):
    return torch.zeros((n, 3, 32, 32), dtype=torch.uint8)


MEAN, STD = torch.zeros(3), torch.ones(3)


def test_the_shift_that_turns_empty_views_right_is_chosen_and_folded_in():
    net = net_with_logits(1.1)
    y = torch.tensor([9] * 8 + [3] * 2)  # mostly empty views: calling them "none" wins
    result = train.calibrate_none(net, images(10), y, MEAN, STD)
    assert result["none_logit_bias"] == 1.25  # the first grid step above the margin
    assert result["accuracy_before"] == pytest.approx(0.2) and result["accuracy_after"] == pytest.approx(0.8)
    bias = net.classifier[-1].bias.detach()
    assert bias[9].item() == pytest.approx(1.25) and bias[3].item() == pytest.approx(1.1)
    assert all(bias[k].item() == 0 for k in range(10) if k not in (3, 9))
    assert sorted(result["grid"]) == sorted(f"{0.25 * k:g}" for k in range(13))


def test_no_shift_when_none_does_not_help_and_ties_take_the_smallest():
    net = net_with_logits(1.1)
    y = torch.tensor([3] * 10)  # no empty view: every shift up to the margin ties at 100%
    result = train.calibrate_none(net, images(10), y, MEAN, STD)
    assert result["none_logit_bias"] == 0.0 and result["accuracy_after"] == pytest.approx(1.0)
    assert net.classifier[-1].bias[9].item() == 0
