#!/usr/bin/env python3
"""Accuracy of the shipped LocNet (onnxruntime) on a labelled folder under appearance shifts that the
generator rarely or never produces: inverted colours, strong gamma, swapped channels, gray, heavy
noise, blur, low contrast, a colour cast. Prints one JSON object.

    .venv/bin/python tools/locnet/stress_eval.py DIR [--card models/locnet.json]
DIR: a folder of `anv1 dataset` rendered with a seed never used for training.
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pngio  # noqa: E402
from train import read_labels  # noqa: E402


def blur(x):
    k = np.array([1, 4, 6, 4, 1], np.float32) / 16
    p = np.pad(x, ((0, 0), (2, 2), (2, 2), (0, 0)), mode="edge")
    h = sum(k[i] * p[:, :, i:i + x.shape[2], :] for i in range(5))
    return sum(k[i] * h[:, i:i + x.shape[1], :, :] for i in range(5))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--card", default="models/locnet.json")
    args = ap.parse_args()
    import onnxruntime as ort
    card_path = pathlib.Path(args.card)
    card = json.loads(card_path.read_text())
    sess = ort.InferenceSession(str(card_path.parent / card["model"]), providers=["CPUExecutionProvider"])
    items = read_labels(args.dir)
    x = np.stack([pngio.to_rgb(pngio.read_png(pathlib.Path(args.dir) / f)) for f, _ in items]).astype(np.float32)
    y = np.array([c for _, c in items])
    rng = np.random.default_rng(0)
    gray = x @ np.float32([0.299, 0.587, 0.114])
    shifts = {
        "none": x,
        "inverted colours": 255 - x,
        "gamma 0.5 (washed out)": 255 * (x / 255) ** 0.5,
        "gamma 2.0 (dark)": 255 * (x / 255) ** 2.0,
        "channels BGR": x[..., ::-1],
        "channels GBR": x[..., [1, 2, 0]],
        "gray": np.repeat(gray[..., None], 3, axis=3),
        "noise sigma 20": x + rng.normal(0, 20, x.shape),
        "blur 5x5 twice": blur(blur(x)),
        "contrast 0.5": 128 + (x - 128) * 0.5,
        "colour cast (1.3, 1.0, 0.7)": x * np.float32([1.3, 1.0, 0.7]),
    }
    mean = np.asarray(card["input"]["mean"], np.float32)
    std = np.asarray(card["input"]["std"], np.float32)
    out = {"dir": args.dir, "images": int(len(y)), "sha256": card["sha256"], "accuracy": {}}
    for name, xs in shifts.items():
        # Shifted images are quantised back to 8 bits, as a camera would deliver them.
        q = np.clip(np.round(xs), 0, 255).astype(np.float32)
        inp = ((q / 255 - mean) / std).transpose(0, 3, 1, 2).astype(np.float32)
        pred = np.concatenate([sess.run([card["output"]["name"]], {card["input"]["name"]: inp[i:i + 256]})[0].argmax(1)
                               for i in range(0, len(inp), 256)])
        out["accuracy"][name] = float((pred == y).mean())
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
