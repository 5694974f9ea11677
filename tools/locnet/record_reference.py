#!/usr/bin/env python3
"""Records reference inputs and onnxruntime outputs for the C++ LocNet test (tests/locnet).

Run from the repository root with the test Python (it has onnxruntime):
    .venv/bin/python tools/locnet/record_reference.py [--images DIR]
It writes tests/data/locnet/reference.json plus the PNG inputs and one raw preprocessed tensor:
  - images at the network size (taken from DIR, a folder of `anv1 dataset`, when given, else
    deterministic synthetic scenes), a gray one, an RGBA one and one at twice the size (made by
    pixel replication, so INTER_AREA's 2x2 averaging gives back the small image exactly);
  - for each: the preprocessed network input (numpy, the card's mean/std) and onnxruntime's
    probabilities on it; for the first image the preprocessed floats too (preprocess.f32).
Re-run it whenever models/locnet.onnx changes: the test refuses a reference of another sha256.
"""
import argparse
import json
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pngio  # noqa: E402


def preprocess(rgb, card):
    """(H, W, 3) uint8 at the network size -> (3, H, W) float32, as the C++ LocNet does."""
    inp = card["input"]
    x = rgb.astype(np.float32) * np.float32(inp["scale"])
    mean = np.asarray(inp["mean"], np.float32)
    std = np.asarray(inp["std"], np.float32)
    return ((x - mean) / std).transpose(2, 0, 1).astype(np.float32)


def synthetic_scene(rng, size):
    """A plain backdrop with a coloured blob and a little texture, as a deterministic stand-in."""
    img = np.empty((size, size, 3), np.float32)
    img[:] = rng.uniform(40, 220, 3)
    yy, xx = np.mgrid[0:size, 0:size]
    cy, cx, r = rng.uniform(4, size - 4), rng.uniform(4, size - 4), rng.uniform(3, size / 6)
    mask = (yy - cy) ** 2 + (xx - cx) ** 2 < r * r
    img[mask] = rng.uniform(0, 255, 3)
    img += rng.normal(0, 6, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--card", default="models/locnet.json")
    ap.add_argument("--out", default="tests/data/locnet")
    ap.add_argument("--images", help="a folder with labels.csv and PNGs to take real inputs from")
    ap.add_argument("--count", type=int, default=6, help="images at the network size")
    ap.add_argument("--seed", type=int, default=5)
    args = ap.parse_args()

    import onnxruntime as ort
    card_path = pathlib.Path(args.card)
    card = json.loads(card_path.read_text())
    model_path = card_path.parent / card["model"]
    size_w, size_h = card["input"]["width"], card["input"]["height"]
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(args.seed)

    images = []  # (file name, array as stored, rgb at network size)
    if args.images:
        from train import read_labels
        rows = read_labels(args.images)
        picks = rng.choice(len(rows), size=min(args.count, len(rows)), replace=False)
        for k, i in enumerate(sorted(picks)):
            a = pngio.to_rgb(pngio.read_png(pathlib.Path(args.images) / rows[i][0]))
            images.append((f"ref_{k}.png", a, a))
    while len(images) < args.count:
        a = synthetic_scene(rng, size_w)
        images.append((f"ref_{len(images)}.png", a, a))
    base = images[0][2]
    gray = np.round(base.astype(np.float32) @ np.float32([0.299, 0.587, 0.114])).astype(np.uint8)
    images.append(("ref_gray.png", gray[:, :, None], pngio.to_rgb(gray[:, :, None])))
    rgba = np.concatenate([base, rng.integers(0, 256, (size_h, size_w, 1), dtype=np.uint8)], axis=2)
    images.append(("ref_rgba.png", rgba, pngio.to_rgb(rgba)))
    big = np.repeat(np.repeat(images[1][2], 2, axis=0), 2, axis=1)
    images.append(("ref_2x.png", big, images[1][2]))

    sess_opts = ort.SessionOptions()
    sess_opts.intra_op_num_threads = 1
    sess = ort.InferenceSession(str(model_path), sess_opts, providers=["CPUExecutionProvider"])
    in_name, out_name = card["input"]["name"], card["output"]["name"]
    cases = []
    for name, stored, rgb in images:
        pngio.write_png(out / name, stored)
        back = pngio.read_png(out / name)
        assert np.array_equal(back, stored.reshape(back.shape)), name
        x = preprocess(rgb, card)[None]
        probs = sess.run([out_name], {in_name: x})[0][0]
        cases.append({"file": name, "shape": list(stored.shape), "probs": [float(p) for p in probs],
                      "class": int(np.argmax(probs))})
    pre = preprocess(images[0][2], card)
    pre.astype("<f4").tofile(out / "preprocess.f32")
    # A raw batch: random network inputs, as forward() takes them.
    batch = rng.normal(0, 1, (3, 3, size_h, size_w)).astype(np.float32)
    batch.astype("<f4").tofile(out / "tensor_batch3.f32")
    tensor_probs = sess.run([out_name], {in_name: batch})[0]
    ref = {
        "about": "onnxruntime outputs on these inputs; written by tools/locnet/record_reference.py",
        "model_sha256": card["sha256"],
        "onnxruntime": ort.__version__,
        "tolerance": 1e-4,
        "cases": cases,
        "preprocess": {"image": images[0][0], "file": "preprocess.f32", "shape": [3, size_h, size_w]},
        "tensor": {"file": "tensor_batch3.f32", "batch": 3, "probs": tensor_probs.astype(float).tolist()},
    }
    (out / "reference.json").write_text(json.dumps(ref, indent=1) + "\n")
    print(f"wrote {len(cases)} cases, preprocess.f32 and a batch of 3 to {out}/reference.json")


if __name__ == "__main__":
    main()
