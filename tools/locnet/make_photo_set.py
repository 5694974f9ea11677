#!/usr/bin/python3
"""Composes LocNet's real-photograph test set: photographed objects on real backdrops, framed as a NAO
camera sees them, labelled like `anv1 dataset` (labels.csv: file, class_id, class_name, u, v, backdrop,
object), for `anv1 locnet eval DIR`.

    tools/locnet/make_photo_set.py --out D --backdrop plain|textured [--count 2000] [--seed 9301]
                                   [--images .cache/locnet-images] [--width 320 --height 240]

Sources (tools/locnet/setup_images.sh): test/objects (tuxpaint-stamps-default's photographed things,
cut out with alpha) and test/backdrops (mate-backgrounds' and lomiri-wallpapers-20.04's photographs).
Training (anv1 dataset --images .cache/locnet-images/train) never draws from these packages.

A frame, 4:3 like the NAO's cameras:
- backdrop: `plain`, a painted wall (one muted colour, HSV saturation <= 0.35, lit by a linear gradient
  with a vignette); or `textured`, a random crop of a backdrop photograph, 4:3, mirrored at random.
  Backdrops are desaturated to HSV saturation <= 0.35 (the clutter rule: the object is the one
  saturated thing in view, so a photograph's own flower or ladybird is not a second object).
- distractors: 0-2 (--distractors) other photographed things, desaturated to <= 0.35 and darkened or lightened at
  random, placed anywhere (they never change the label);
- the object (classes 0-8): a photographed thing whose opaque pixels' median saturation is >= 0.45,
  scaled so that its box's longer side is 0.09-0.3 of the frame's (as in the renders), mirrored at
  random, its box centre drawn inside its cell at least 0.03 of the frame from any cell border or edge;
  with a soft shadow below it. Class 9 (none): no object.
- the camera: exposure x0.6-1.5, white balance x0.85-1.15 per channel, gamma 0.7-1.4, lens blur
  (Gaussian, radius 0-1.2 px), sensor noise (sigma 0-8), JPEG quality 35-95.
Photographs are kept at 1024 pixels (backdrops) and 256 (things) on their longer side.
Classes come in shuffled blocks of 10 (balanced within one image). Everything is drawn from --seed;
the same seed and sources give the same files. Needs PIL (Debian's python3-pil) and numpy.
"""
import argparse
import csv
import io
import json
import pathlib
import sys

import numpy as np
from PIL import Image, ImageFilter

CELLS = ["top-left", "top-center", "top-right", "left", "center", "right", "bottom-left", "bottom-center",
         "bottom-right", "none"]
SATURATION_CAP = 0.35
OBJECT_SATURATION = 0.45
MARGIN = 0.03


def hsv_saturation(rgb):
    """HSV saturation in [0, 1] of float RGB in [0, 1] (..., 3)."""
    mx, mn = rgb.max(-1), rgb.min(-1)
    return np.where(mx > 0, (mx - mn) / np.maximum(mx, 1e-9), 0.0)


def cap_saturation(rgb, cap=SATURATION_CAP):
    """Moves each pixel toward its HSV value (max channel) until its saturation is <= cap: hue and value kept."""
    mx = rgb.max(-1, keepdims=True)
    s = hsv_saturation(rgb)[..., None]
    k = np.where(s > cap, cap / np.maximum(s, 1e-9), 1.0)
    return mx - (mx - rgb) * k


def load_objects(folder):
    """Photographed things: RGBA arrays cropped to their alpha box, split into saturated (objects) and the rest."""
    objects, others = [], []
    for p in sorted(folder.glob("*.png")):
        im = Image.open(p).convert("RGBA")
        a = np.asarray(im).astype(np.float64) / 255.0
        opaque = a[..., 3] > 0.5
        if opaque.sum() < 400:
            continue
        ys, xs = np.nonzero(opaque)
        a = a[ys.min():ys.max() + 1, xs.min():xs.max() + 1]
        # Things are pasted at most 0.3 of a frame wide: kept at 256 pixels at most, for speed.
        k = 256 / max(a.shape[:2])
        if k < 1:
            a = resize(a, int(round(a.shape[1] * k)), int(round(a.shape[0] * k)))
        sat = float(np.median(hsv_saturation(a[..., :3])[a[..., 3] > 0.5]))
        (objects if sat >= OBJECT_SATURATION else others).append((p.name, a, sat))
    return objects, others


def resize(a, w, h):
    """Float image resize through PIL (area-like for shrinking)."""
    mode_arr = np.clip(a * 255.0 + 0.5, 0, 255).astype(np.uint8)
    im = Image.fromarray(mode_arr)
    return np.asarray(im.resize((max(1, w), max(1, h)), Image.LANCZOS)).astype(np.float64) / 255.0


def plain_wall(rng, w, h):
    v = rng.uniform(0.3, 0.95)
    s = rng.uniform(0.0, SATURATION_CAP)
    hue = rng.uniform(0, 2 * np.pi)
    colour = np.array([v * (1 - s * 0.5 * (1 + np.cos(hue + 2 * np.pi * k / 3))) for k in range(3)])
    yy, xx = np.mgrid[0:h, 0:w]
    xx, yy = xx / (w - 1) - 0.5, yy / (h - 1) - 0.5
    angle = rng.uniform(0, 2 * np.pi)
    ramp = 1 + rng.uniform(0.0, 0.5) * (np.cos(angle) * xx + np.sin(angle) * yy)
    vignette = 1 - rng.uniform(0.0, 0.35) * (xx ** 2 + yy ** 2) * 2
    return np.clip(colour[None, None, :] * (ramp * vignette)[..., None], 0, 1)


def textured_wall(rng, backdrops, w, h):
    b = backdrops[rng.integers(len(backdrops))]
    bh, bw = b.shape[:2]
    cw = int(min(bw, bh * w / h) * rng.uniform(0.35, 1.0))
    ch = int(cw * h / w)
    x0, y0 = rng.integers(0, bw - cw + 1), rng.integers(0, bh - ch + 1)
    crop = b[y0:y0 + ch, x0:x0 + cw]
    if rng.random() < 0.5:
        crop = crop[:, ::-1]
    return cap_saturation(resize(crop, w, h))


def paste(frame, thing, cx, cy, shadow=0.0, rng=None):
    """Alpha-composites float RGBA `thing` with its centre at pixel (cx, cy); clipped at the frame's edges.
    `shadow` > 0 first darkens a blurred, offset copy of its alpha below it."""
    h, w = frame.shape[:2]
    th, tw = thing.shape[:2]
    x0, y0 = int(round(cx - tw / 2)), int(round(cy - th / 2))
    layers = []
    if shadow > 0:
        alpha = Image.fromarray(np.clip(thing[..., 3] * 255, 0, 255).astype(np.uint8))
        alpha = np.asarray(alpha.filter(ImageFilter.GaussianBlur(max(1.0, tw / 12)))).astype(np.float64) / 255
        layers.append((np.zeros_like(thing[..., :3]), alpha * shadow, x0 + tw // 12, y0 + th // 10))
    layers.append((thing[..., :3], thing[..., 3], x0, y0))
    for rgb, alpha, lx, ly in layers:
        fx0, fy0, fx1, fy1 = max(lx, 0), max(ly, 0), min(lx + tw, w), min(ly + th, h)
        if fx0 >= fx1 or fy0 >= fy1:
            continue
        sub = (slice(fy0 - ly, fy1 - ly), slice(fx0 - lx, fx1 - lx))
        a = alpha[sub][..., None]
        frame[fy0:fy1, fx0:fx1] = frame[fy0:fy1, fx0:fx1] * (1 - a) + rgb[sub] * a


def camera(rng, frame):
    """Exposure, white balance, gamma, lens blur, noise and JPEG: returns uint8 RGB."""
    x = frame * rng.uniform(0.6, 1.5) * rng.uniform(0.85, 1.15, size=3)[None, None, :]
    x = np.clip(x, 0, 1) ** rng.uniform(0.7, 1.4)
    im = Image.fromarray(np.clip(x * 255 + 0.5, 0, 255).astype(np.uint8))
    radius = rng.uniform(0.0, 1.2)
    if radius > 0.2:
        im = im.filter(ImageFilter.GaussianBlur(radius))
    a = np.asarray(im).astype(np.float64) + rng.normal(0, rng.uniform(0, 8.0), size=(im.height, im.width, 3))
    im = Image.fromarray(np.clip(a + 0.5, 0, 255).astype(np.uint8))
    buf = io.BytesIO()
    im.save(buf, format="JPEG", quality=int(rng.integers(35, 96)))
    return np.asarray(Image.open(io.BytesIO(buf.getvalue())).convert("RGB"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, type=pathlib.Path)
    ap.add_argument("--backdrop", required=True, choices=["plain", "textured"])
    ap.add_argument("--count", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=9301)
    ap.add_argument("--images", type=pathlib.Path,
                    default=pathlib.Path(__file__).resolve().parents[2] / ".cache" / "locnet-images")
    ap.add_argument("--distractors", type=int, default=2, help="most distractors per frame (0-8)")
    ap.add_argument("--width", type=int, default=320)
    ap.add_argument("--height", type=int, default=240)
    a = ap.parse_args(argv)
    if not 1 <= a.count <= 100000 or not 32 <= a.width <= 2048 or not 24 <= a.height <= 2048 \
            or not 0 <= a.distractors <= 8:
        ap.error("--count must be in [1, 100000], --width in [32, 2048], --height in [24, 2048], "
                 "--distractors in [0, 8]")
    if (a.out / "labels.csv").exists():
        ap.error(f"--out: {a.out} already holds labels.csv")
    objects, others = load_objects(a.images / "test" / "objects")
    backdrops = []
    for p in sorted((a.images / "test" / "backdrops").glob("*.jpg")):
        im = Image.open(p).convert("RGB")
        im.thumbnail((1024, 1024), Image.LANCZOS)  # crops are framed at 320 x 240: 1024 keeps their detail
        backdrops.append(np.asarray(im).astype(np.float64) / 255.0)
    if not objects or not backdrops:
        ap.error(f"{a.images}/test holds no objects or backdrops: run tools/locnet/setup_images.sh first")
    a.out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(a.seed)
    w, h = a.width, a.height
    rows, perm = [], None
    for i in range(a.count):
        if i % 10 == 0:
            perm = rng.permutation(10)
        cls = int(perm[i % 10])
        frame = plain_wall(rng, w, h) if a.backdrop == "plain" else textured_wall(rng, backdrops, w, h)
        for _ in range(int(rng.integers(0, a.distractors + 1))):
            _, t, _ = others[rng.integers(len(others))] if others and rng.random() < 0.5 else \
                objects[rng.integers(len(objects))]
            t = t.copy()
            t[..., :3] = np.clip(cap_saturation(t[..., :3]) * rng.uniform(0.6, 1.3), 0, 1)
            side = rng.uniform(0.08, 0.3) * w
            k = side / max(t.shape[:2])
            paste(frame, resize(t, int(t.shape[1] * k), int(t.shape[0] * k)), rng.uniform(0, w), rng.uniform(0, h))
        name, u, v = "absent", -1.0, -1.0
        if cls != 9:
            name, t, _ = objects[rng.integers(len(objects))]
            if rng.random() < 0.5:
                t = t[:, ::-1]
            extent = rng.uniform(0.09, 0.3)
            # The box's longer side in frame units (width for width, height for height).
            k = extent / max(t.shape[1] / w, t.shape[0] / h)
            tw, th = max(2, int(round(t.shape[1] * k))), max(2, int(round(t.shape[0] * k)))
            col, row = cls % 3, cls // 3
            # Inside the cell, at least MARGIN from each of its borders (the border rule of the renders).
            u = col / 3 + MARGIN + rng.random() * (1 / 3 - 2 * MARGIN)
            v = row / 3 + MARGIN + rng.random() * (1 / 3 - 2 * MARGIN)
            paste(frame, resize(t, tw, th), u * w, v * h, shadow=rng.uniform(0.2, 0.5))
        img = camera(rng, frame)
        fname = f"{i:06d}.png"
        Image.fromarray(img).save(a.out / fname)
        rows.append([fname, cls, CELLS[cls], f"{u:.5f}", f"{v:.5f}", a.backdrop, name])
    with open(a.out / "labels.csv", "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["file", "class_id", "class_name", "u", "v", "backdrop", "object"])
        wr.writerows(rows)
    info = {"count": a.count, "seed": a.seed, "backdrop": a.backdrop, "size": [w, h],
            "objects": [n for n, _, _ in objects], "distractors_desaturated": [n for n, _, _ in others],
            "backdrops": len(backdrops), "sources": str(a.images / "MANIFEST.tsv")}
    (a.out / "photo_set.json").write_text(json.dumps(info, indent=2) + "\n")
    print(json.dumps({"out": str(a.out), "count": a.count, "objects": len(objects), "backdrops": len(backdrops)}))


if __name__ == "__main__":
    sys.exit(main())
