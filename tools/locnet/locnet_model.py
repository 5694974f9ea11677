"""LocNet: a VGG16-style CNN (13 3x3 convolutions in 5 blocks, max-pooling after each block, as VGG16)
with a width multiplier, shrunk fully-connected layers and 10 outputs (the anv1::Cell order).

Batch normalisation after every convolution (the vgg16_bn variant) lets it train from scratch in a few
epochs; the ONNX exporter folds it into the convolutions in eval mode, so the file holds only Conv,
Relu, MaxPool, Flatten, Gemm and a 2-D Softmax: operators OpenCV 4.6's DNN importer reads correctly.
"""
import hashlib
import json

import torch
import torch.nn as nn

CLASSES = ["top-left", "top-center", "top-right", "left", "center", "right",
           "bottom-left", "bottom-center", "bottom-right", "none"]

# VGG16 configuration D: channel counts, "M" = 2x2 max-pool.
VGG16_CFG = [64, 64, "M", 128, 128, "M", 256, 256, 256, "M", 512, 512, 512, "M", 512, 512, 512, "M"]

INPUT_NAME = "image"
OUTPUT_NAME = "probs"


def conv_channels(width):
    return [c if c == "M" else max(4, int(round(c * width))) for c in VGG16_CFG]


class LocNet(nn.Module):
    def __init__(self, width=0.125, input_size=64, fc=128, dropout=0.3, num_classes=10):
        super().__init__()
        if input_size % 32 != 0:
            raise ValueError(f"input_size must be a multiple of 32 (5 poolings), got {input_size}")
        layers, cin = [], 3
        for c in conv_channels(width):
            if c == "M":
                layers.append(nn.MaxPool2d(2, 2))
            else:
                layers += [nn.Conv2d(cin, c, 3, padding=1, bias=False), nn.BatchNorm2d(c), nn.ReLU(inplace=True)]
                cin = c
        self.features = nn.Sequential(*layers)
        side = input_size // 32
        # VGG16's three fully-connected layers (4096, 4096, 1000), shrunk to fc, fc, 10.
        self.classifier = nn.Sequential(
            nn.Linear(cin * side * side, fc), nn.ReLU(inplace=True), nn.Dropout(dropout),
            nn.Linear(fc, fc), nn.ReLU(inplace=True), nn.Dropout(dropout),
            nn.Linear(fc, num_classes))

    def forward(self, x):
        x = self.features(x)
        # torch.flatten exports as ONNX Flatten(axis=1); view/reshape(-1) breaks OpenCV 4.6 at batch > 1.
        x = torch.flatten(x, 1)
        return self.classifier(x)


class WithSoftmax(nn.Module):
    """The exported graph: logits -> probabilities (2-D Softmax over classes, safe in OpenCV 4.6)."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, x):
        return torch.softmax(self.net(x), dim=1)


def export_onnx(net, path, input_size, opset=11):
    """Writes the ONNX file and returns its operators (check_ops)."""
    net.eval()
    dummy = torch.zeros(1, 3, input_size, input_size)
    torch.onnx.export(WithSoftmax(net), dummy, str(path), input_names=[INPUT_NAME], output_names=[OUTPUT_NAME],
                      dynamic_axes={INPUT_NAME: {0: "batch"}, OUTPUT_NAME: {0: "batch"}}, opset_version=opset,
                      do_constant_folding=True)
    _inline_identity_constants(path)
    return check_ops(path)


def _inline_identity_constants(path):
    """The exporter de-duplicates equal constants (e.g. all-zero folded biases) through Identity nodes;
    copy the constant instead so that the graph holds only the verified operators."""
    import onnx
    model = onnx.load(str(path))
    inits = {t.name: t for t in model.graph.initializer}
    keep = []
    for node in model.graph.node:
        if node.op_type == "Identity" and node.input[0] in inits:
            t = onnx.TensorProto()
            t.CopyFrom(inits[node.input[0]])
            t.name = node.output[0]
            model.graph.initializer.append(t)
        else:
            keep.append(node)
    if len(keep) != len(model.graph.node):
        del model.graph.node[:]
        model.graph.node.extend(keep)
        onnx.save(model, str(path))


SAFE_OPS = {"Conv", "Relu", "MaxPool", "Flatten", "Gemm", "Softmax"}


def check_ops(path):
    """Refuses a graph with an operator outside the set verified with OpenCV 4.6's DNN module.

    Verified (outputs within ~1e-6 of torch's exporter at opsets 11/13/17): Conv, Relu, MaxPool,
    Flatten, Gemm and a 2-D Softmax. Known to break there: flatten written as view/reshape(-1) with a
    batch above 1, Squeeze with axes as an input, ReduceMean at opset 18 (silently wrong),
    LayerNormalization, a 4-D Softmax at opset 11.
    """
    import onnx
    model = onnx.load(str(path))
    onnx.checker.check_model(model)
    ops = {n.op_type for n in model.graph.node}
    bad = ops - SAFE_OPS
    if bad:
        raise RuntimeError(f"{path}: operators not verified with OpenCV 4.6: {sorted(bad)}")
    return sorted(ops)


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def write_card(path, card):
    tmp = str(path) + ".tmp"
    with open(tmp, "w") as f:
        json.dump(card, f, indent=2)
        f.write("\n")
    import os
    os.replace(tmp, path)
