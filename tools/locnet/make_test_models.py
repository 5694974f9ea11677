#!/usr/bin/python3
"""Writes the small, deliberately wrong models that tests/locnet uses for its error cases into
tests/data/locnet/bad/ (each a few KB, with a card whose sha256 matches, so that only the shape is
wrong): five_classes (output 1x5), gray_input (expects 1 channel), logits (no softmax).
Run from the repository root: /usr/bin/python3 tools/locnet/make_test_models.py
"""
import json
import pathlib
import sys

import torch
import torch.nn as nn

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import locnet_model as lm  # noqa: E402


class Tiny(nn.Module):
    def __init__(self, cin, classes, softmax):
        super().__init__()
        self.conv = nn.Conv2d(cin, 4, 3, padding=1)
        self.pool = nn.AdaptiveAvgPool2d(1)
        self.fc = nn.Linear(4, classes)
        self.softmax = softmax

    def forward(self, x):
        x = torch.flatten(self.pool(torch.relu(self.conv(x))), 1)
        x = self.fc(x)
        return torch.softmax(x, dim=1) if self.softmax else x * 10.0


def main():
    out = pathlib.Path("tests/data/locnet/bad")
    out.mkdir(parents=True, exist_ok=True)
    card = json.loads(pathlib.Path("models/locnet.json").read_text())
    torch.manual_seed(3)
    for name, cin, classes, softmax in (("five_classes", 3, 5, True), ("gray_input", 1, 10, True),
                                        ("logits", 3, 10, False)):
        net = Tiny(cin, classes, softmax).eval()
        path = out / f"{name}.onnx"
        torch.onnx.export(net, torch.zeros(1, cin, 64, 64), str(path), input_names=[lm.INPUT_NAME],
                          output_names=[lm.OUTPUT_NAME], dynamic_axes={lm.INPUT_NAME: {0: "batch"}}, opset_version=11)
        c = {k: card[k] for k in ("format", "classes", "input", "output")}
        c.update(model=path.name, sha256=lm.sha256_of(path), about=f"test fixture: {name}")
        lm.write_card(out / f"{name}.json", c)
        print("wrote", path)


if __name__ == "__main__":
    main()
