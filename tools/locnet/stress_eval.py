#!/usr/bin/env python3
"""Accuracy of the shipped LocNet (onnxruntime) on a labelled folder under appearance shifts that the
generator rarely or never produces: inverted colours, strong gamma, swapped channels, gray, heavy
noise, darkening, blur, low contrast, a colour cast, JPEG compression. Prints one JSON object.

    .venv/bin/python tools/locnet/stress_eval.py DIR [--card models/locnet.json] [--limit N] [--record KEY]
DIR: a folder of `anv1 dataset` rendered with a seed never used for training.
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import locnet_model as lm  # noqa: E402
import pngio  # noqa: E402
from train import read_labels  # noqa: E402


def blur(x):
    k = np.array([1, 4, 6, 4, 1], np.float32) / 16
    p = np.pad(x, ((0, 0), (2, 2), (2, 2), (0, 0)), mode="edge")
    h = sum(k[i] * p[:, :, i:i + x.shape[2], :] for i in range(5))
    return sum(k[i] * h[:, i:i + x.shape[1], :, :] for i in range(5))


# Baseline JPEG's lossy steps (YCbCr, 4:2:0 chroma, 8x8 DCT, the standard tables scaled by quality),
# without its lossless entropy coding: Debian's python3 here has no JPEG codec.
_LUMA = np.array([16, 11, 10, 16, 24, 40, 51, 61, 12, 12, 14, 19, 26, 58, 60, 55, 14, 13, 16, 24, 40, 57, 69, 56,
                  14, 17, 22, 29, 51, 87, 80, 62, 18, 22, 37, 56, 68, 109, 103, 77, 24, 35, 55, 64, 81, 104, 113, 92,
                  49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99], np.float32).reshape(8, 8)
_CHROMA = np.full((8, 8), 99, np.float32)
_CHROMA[:4, :4] = np.array([17, 18, 24, 47, 18, 21, 26, 66, 24, 26, 56, 99, 47, 66, 99, 99], np.float32).reshape(4, 4)


def _dct_matrix():
    k = np.arange(8)
    m = np.cos((2 * k[None, :] + 1) * k[:, None] * np.pi / 16) * np.sqrt(2 / 8)
    m[0] /= np.sqrt(2)
    return m.astype(np.float32)


def _quantise_plane(p, table):
    """p: (N, H, W) with H, W multiples of 8, values centred on 0."""
    n, h, w = p.shape
    d = _dct_matrix()
    b = p.reshape(n, h // 8, 8, w // 8, 8).transpose(0, 1, 3, 2, 4)
    c = d @ b @ d.T
    c = np.round(c / table) * table
    return (d.T @ c @ d).transpose(0, 1, 3, 2, 4).reshape(n, h, w)


def jpeg_like(x, quality):
    s = 5000 / quality if quality < 50 else 200 - 2 * quality
    luma = np.clip(np.floor((_LUMA * s + 50) / 100), 1, 255)
    chroma = np.clip(np.floor((_CHROMA * s + 50) / 100), 1, 255)
    r, g, b = x[..., 0], x[..., 1], x[..., 2]
    y = 0.299 * r + 0.587 * g + 0.114 * b
    cb = 128 - 0.168736 * r - 0.331264 * g + 0.5 * b
    cr = 128 + 0.5 * r - 0.418688 * g - 0.081312 * b
    y = _quantise_plane(y - 128, luma) + 128
    chans = []
    for c in (cb, cr):
        n, h, w = c.shape
        sub = c.reshape(n, h // 2, 2, w // 2, 2).mean(axis=(2, 4))
        if (h // 2) % 8 == 0 and (w // 2) % 8 == 0:
            sub = _quantise_plane(sub - 128, chroma) + 128
        chans.append(np.repeat(np.repeat(sub, 2, axis=1), 2, axis=2))
    cb, cr = chans
    return np.stack([y + 1.402 * (cr - 128), y - 0.344136 * (cb - 128) - 0.714136 * (cr - 128),
                     y + 1.772 * (cb - 128)], axis=-1)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir")
    ap.add_argument("--card", default="models/locnet.json")
    ap.add_argument("--limit", type=int, default=0, help="only the first N images (0 = all)")
    ap.add_argument("--record", metavar="KEY",
                    help="also write the accuracies into the card as metrics.KEY (e.g. robustness_textured)")
    args = ap.parse_args()
    import onnxruntime as ort
    card_path = pathlib.Path(args.card)
    card = json.loads(card_path.read_text())
    sess = ort.InferenceSession(str(card_path.parent / card["model"]), providers=["CPUExecutionProvider"])
    items = read_labels(args.dir)
    if args.limit > 0:
        items = items[:args.limit]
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
        "dark (x0.35)": x * 0.35,
        "blur 5x5 twice": blur(blur(x)),
        "contrast 0.5": 128 + (x - 128) * 0.5,
        "colour cast (1.3, 1.0, 0.7)": x * np.float32([1.3, 1.0, 0.7]),
        "JPEG quality 20 (lossy steps)": jpeg_like(x, 20),
        "JPEG quality 10 (lossy steps)": jpeg_like(x, 10),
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
    if args.record:
        card["metrics"][args.record] = out["accuracy"]
        made = pathlib.Path(args.dir) / "dataset.json"
        what = pathlib.Path(args.dir).name
        if made.is_file():
            d = json.loads(made.read_text())
            what = f"anv1 dataset --scene {d['scene']} --split {d['split']} --seed {d['seed']}"
        card["metrics"][args.record + "_note"] = f"tools/locnet/stress_eval.py on the first {len(y)} images of {what}"
        lm.write_card(card_path, card)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
