#!/usr/bin/python3
"""Trains LocNet and writes the shipped model: <out>/locnet.onnx and its card <out>/locnet.json.

Data: rendered with `anv1 dataset` (--anv1 BINARY; a training set and a fresh test set from seeds
never used for training) or read from folders (--data DIR [--test-data DIR]) holding PNGs and a
labels.csv (columns: file, class id, class name, u, v). The training set is split into train and
validation parts by a seeded shuffle.

Runs under Debian's /usr/bin/python3 (it owns torch 1.13). Reproduce the shipped model with
    tools/locnet/train.sh            (= python3 tools/locnet/train.py --anv1 build/apps/anv1/anv1 --out models)
Everything is seeded; with the same torch build and thread count the result repeats.
"""
import argparse
import csv
import datetime
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import locnet_model as lm  # noqa: E402
import pngio  # noqa: E402

CARD_FORMAT = "anv1-locnet-card/1"


def log(msg):
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", flush=True)


# ---------------------------------------------------------------------------------------------
# data

def read_labels(folder):
    """Reads labels.csv -> list of (file, class id). Accepts a header naming the columns, or none."""
    path = pathlib.Path(folder) / "labels.csv"
    if not path.is_file():
        raise SystemExit(f"train.py: {path} not found")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    if not rows:
        raise SystemExit(f"train.py: {path} is empty")
    file_col, id_col, start = 0, 1, 0
    header = [h.strip().lower() for h in rows[0]]
    if not header[1].lstrip("-").isdigit():
        start = 1
        file_col = next((i for i, h in enumerate(header) if h in ("file", "filename", "path", "image")), 0)
        id_col = next((i for i, h in enumerate(header)
                       if h in ("class_id", "class id", "classid", "id", "label", "class")), 1)
    out = []
    for r in rows[start:]:
        cid = int(r[id_col])
        if not 0 <= cid < 10:
            raise SystemExit(f"train.py: {path}: class id {cid} outside 0..9")
        out.append((r[file_col].strip(), cid))
    return out


def load_folder(folder, size):
    """All images of a folder as uint8 (N, 3, size, size) RGB and int64 labels (N,)."""
    items = read_labels(folder)
    x = np.empty((len(items), 3, size, size), dtype=np.uint8)
    y = np.empty(len(items), dtype=np.int64)
    for i, (name, cid) in enumerate(items):
        a = pngio.to_rgb(pngio.read_png(pathlib.Path(folder) / name))
        if a.shape[:2] != (size, size):
            raise SystemExit(f"train.py: {name} is {a.shape[1]}x{a.shape[0]}, expected {size}x{size} "
                             f"(render with --image-size {size})")
        x[i] = a.transpose(2, 0, 1)
        y[i] = cid
    return torch.from_numpy(x), torch.from_numpy(y)


def render(anv1, out, count, size, seed, scene="mixed", split="train", textured=0.5, photo=0.0, images=None):
    cmd = [str(anv1), "dataset", "--out", str(out), "--count", str(count), "--image-size", str(size), "--seed", str(seed),
           "--scene", scene]
    if scene != "plain":
        cmd += ["--split", split]
    if scene == "mixed":
        cmd += ["--textured", str(textured), "--photo", str(photo)]
    if scene == "photo" or (scene == "mixed" and photo > 0):
        cmd += ["--images", str(images)]
    log("render: " + " ".join(cmd))
    t = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    log(f"render: {count} images in {time.time() - t:.1f}s")


# ---------------------------------------------------------------------------------------------
# augmentation: photometric only, so the object never moves across a cell boundary

def gaussian_kernels(sigmas, radius=2):
    t = torch.arange(-radius, radius + 1, dtype=torch.float32)
    k = torch.exp(-(t[None, :] ** 2) / (2 * sigmas[:, None] ** 2))
    return k / k.sum(1, keepdim=True)  # (N, 2r+1)


def augment(x, g, p):
    """x: float (N, 3, H, W) in [0, 1]. Colour jitter, channel permutation / grayscale (objects and
    backdrops of colours the generator rarely produces), blur, noise. Returns a new tensor in [0, 1]."""
    n = x.shape[0]
    u = lambda *shape: torch.rand(*shape, generator=g)  # noqa: E731
    # Channel permutation: a red ball on a green floor also teaches a blue ball on a red floor.
    perm_mask = u(n) < p["permute"]
    if perm_mask.any():
        perms = torch.stack([torch.randperm(3, generator=g) for _ in range(n)])
        permuted = torch.gather(x, 1, perms[:, :, None, None].expand_as(x))
        x = torch.where(perm_mask[:, None, None, None], permuted, x)
    gray = (0.299 * x[:, 0] + 0.587 * x[:, 1] + 0.114 * x[:, 2])[:, None]
    gray_mask = (u(n) < p["gray"])[:, None, None, None]
    x = torch.where(gray_mask, gray.expand_as(x), x)
    # Saturation, per-channel gain (tint), contrast, brightness.
    s = 1 + (u(n, 1, 1, 1) * 2 - 1) * p["saturation"]
    x = gray + (x - gray) * s
    x = x * (1 + (u(n, 3, 1, 1) * 2 - 1) * p["tint"])
    mean = x.mean(dim=(1, 2, 3), keepdim=True)
    c = 1 + (u(n, 1, 1, 1) * 2 - 1) * p["contrast"]
    x = mean + (x - mean) * c
    x = x + (u(n, 1, 1, 1) * 2 - 1) * p["brightness"]
    # Gaussian blur (separable, per-image sigma) on a fraction of the batch.
    blur_mask = u(n) < p["blur"]
    if blur_mask.any():
        idx = blur_mask.nonzero().squeeze(1)
        xb = x[idx]
        k = gaussian_kernels(0.3 + u(len(idx)) * p["blur_sigma"])  # (m, 5)
        m, _, h, w = xb.shape
        kk = k.repeat_interleave(3, 0)  # (3m, 5): one kernel per image channel
        xb = xb.reshape(1, 3 * m, h, w)
        xb = F.conv2d(F.pad(xb, (2, 2, 0, 0), mode="replicate"), kk[:, None, None, :], groups=3 * m)
        xb = F.conv2d(F.pad(xb, (0, 0, 2, 2), mode="replicate"), kk[:, None, :, None], groups=3 * m)
        x = x.clone()
        x[idx] = xb.reshape(m, 3, h, w)
    # Sensor noise with a per-image level.
    x = x + torch.randn(x.shape, generator=g) * (u(n, 1, 1, 1) * p["noise"])
    return x.clamp_(0, 1)


AUG_DEFAULTS = dict(permute=0.5, gray=0.1, saturation=0.5, tint=0.25, contrast=0.4, brightness=0.25,
                    blur=0.4, blur_sigma=1.2, noise=0.08)


# ---------------------------------------------------------------------------------------------

def normalise(x_uint8, mean, std):
    return (x_uint8.float() / 255.0 - mean[None, :, None, None]) / std[None, :, None, None]


@torch.no_grad()
def predict(net, x_uint8, mean, std, batch=256):
    net.eval()
    out = []
    for i in range(0, len(x_uint8), batch):
        out.append(net(normalise(x_uint8[i:i + batch], mean, std)).argmax(1))
    return torch.cat(out) if out else torch.empty(0, dtype=torch.long)


def images_info(folder):
    """The training photographs as the card records them: the folder's name, its file count and the
    packages they come from (tools/locnet/setup_images.sh's MANIFEST.tsv beside it, when there)."""
    folder = pathlib.Path(folder)
    files = sorted(p.name for p in folder.rglob("*") if p.suffix.lower() in (".png", ".jpg", ".jpeg"))
    info = {"folder": folder.name, "files": len(files)}
    manifest = folder.parent / "MANIFEST.tsv"
    if manifest.is_file():
        with open(manifest, newline="") as f:
            rows = [r for r in csv.DictReader(f, delimiter="\t") if r["split"] == folder.name]
        info["packages"] = sorted({f"{r['package']} {r['version']}" for r in rows})
    return info


# The textured test set's held-out texture families and clutter shapes (anv1 dataset --split test),
# fixed before the model was trained; training (--split train) never draws them.
HELD_OUT = {"room_patterns_train": ["checker", "gradient", "noise", "grid", "wood", "bricks", "stripes", "clouds",
                                    "patches"],
            "room_patterns_test_only": ["cross", "blobs"],
            "clutter_shapes_train": ["box", "cylinder", "poster (box on a wall)"],
            "clutter_shapes_test_only": ["capsule", "ellipsoid"],
            "note": "the object itself (random_object: box, cylinder, sphere, sign) is drawn alike in both"}


@torch.no_grad()
def calibrate_none(net, x_uint8, y, mean, std):
    """Chooses the bias added to the none logit (a shift of the class prior: the training set holds 10%
    none, the textured views that fool the net are mostly empty ones) that maximises accuracy on a fresh
    textured set of the training split, over 0, 0.25, ..., 3 (ties: the smallest), and folds it into the
    last layer, so the exported graph is unchanged in shape."""
    net.eval()
    logits = torch.cat([net(normalise(x_uint8[i:i + 256], mean, std)) for i in range(0, len(y), 256)])
    grid = [0.25 * k for k in range(13)]
    accuracy = []
    for b in grid:
        shifted = logits.clone()
        shifted[:, 9] += b
        accuracy.append((shifted.argmax(1) == y).float().mean().item())
    best = max(range(len(grid)), key=lambda k: (accuracy[k], -k))
    net.classifier[-1].bias[9] += grid[best]
    return {"size": len(y), "split": "train", "none_logit_bias": grid[best],
            "accuracy_before": accuracy[0], "accuracy_after": accuracy[best],
            "grid": {f"{b:g}": a for b, a in zip(grid, accuracy)}}


def test_metrics(pred, y):
    cm = confusion(pred, y)
    per_class = (cm.diag().float() / cm.sum(1).clamp_min(1).float()).tolist()
    return {"accuracy": (pred == y).float().mean().item(), "size": len(y), "confusion": cm.tolist(),
            "per_class_accuracy": per_class, "none_recall": per_class[9]}


def confusion(pred, y):
    m = torch.zeros(10, 10, dtype=torch.long)
    for t, p in zip(y.tolist(), pred.tolist()):
        m[t, p] += 1
    return m


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = ap.add_mutually_exclusive_group(required=True)
    src.add_argument("--anv1", help="the built anv1 binary: render the data with `anv1 dataset`")
    src.add_argument("--data", help="a folder with PNGs and labels.csv (instead of rendering)")
    ap.add_argument("--test-data", help="with --data: a fresh folder for the held-out test accuracy")
    ap.add_argument("--out", required=True, help="folder for locnet.onnx and locnet.json")
    ap.add_argument("--work", help="folder for rendered data (default: a temporary folder)")
    ap.add_argument("--count", type=int, default=8000, help="training + validation images to render")
    ap.add_argument("--test-count", type=int, default=2000, help="fresh test images to render")
    ap.add_argument("--data-seed", type=int, default=101, help="dataset seed of the training set")
    ap.add_argument("--test-seed", type=int, default=9001, help="dataset seed of the fresh plain test set")
    ap.add_argument("--scene", default="mixed", choices=["plain", "textured", "mixed", "photo"],
                    help="rooms of the training set (anv1 dataset --scene)")
    ap.add_argument("--textured", type=float, default=0.5,
                    help="with --scene mixed: the share of textured rooms in the training set")
    ap.add_argument("--photo", type=float, default=0.0,
                    help="with --scene mixed: the share of photo scenes in the training set (needs --images)")
    ap.add_argument("--images", help="folder of training photographs for photo scenes "
                                     "(tools/locnet/setup_images.sh's train/)")
    ap.add_argument("--calibrate-seed", type=int, default=0,
                    help="dataset seed of a fresh textured set of the training split (0 = no calibration): the "
                         "bias added to the none logit is chosen on it, from 0 to 3 in steps of 0.25")
    ap.add_argument("--textured-test-seed", type=int, default=9002,
                    help="dataset seed of the fresh textured test set (held-out split; 0 = none)")
    ap.add_argument("--seed", type=int, default=1, help="seed of initialisation, split, shuffling, augmentation")
    ap.add_argument("--size", type=int, default=64, help="input size (square, multiple of 32)")
    ap.add_argument("--width", type=float, default=0.125, help="width multiplier on VGG16's channels")
    ap.add_argument("--fc", type=int, default=128, help="width of the two hidden fully-connected layers")
    ap.add_argument("--epochs", type=int, default=24)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--lr", type=float, default=2e-3, help="Adam learning rate (cosine-annealed to 0)")
    ap.add_argument("--weight-decay", type=float, default=1e-4)
    ap.add_argument("--val-fraction", type=float, default=0.15)
    ap.add_argument("--threads", type=int, default=1, help="torch threads (the shipped model: 1)")
    ap.add_argument("--opset", type=int, default=11)
    ap.add_argument("--no-augment", action="store_true")
    args = ap.parse_args()

    if args.size % 32 or args.size <= 0:
        ap.error("--size must be a positive multiple of 32")
    if not 0 < args.val_fraction < 1:
        ap.error("--val-fraction must lie in (0, 1)")
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t_start = time.time()

    # --- data
    tmp = None
    textured_dir = calibrate_dir = None
    if args.anv1:
        work = pathlib.Path(args.work) if args.work else pathlib.Path(tmp := tempfile.mkdtemp(prefix="locnet-"))
        if (args.scene == "photo" or args.photo > 0) and not args.images:
            ap.error("photo scenes need --images (tools/locnet/setup_images.sh's train/ folder)")
        train_dir = work / (f"train-{args.scene}-t{args.textured}-p{args.photo}-s{args.data_seed}-n{args.count}-"
                            f"{args.size}px")
        test_dir = work / f"test-plain-s{args.test_seed}-n{args.test_count}-{args.size}px"
        given = [s for s in (args.data_seed, args.test_seed, args.textured_test_seed, args.calibrate_seed) if s]
        if args.data_seed in (args.test_seed, args.textured_test_seed) or len(set(given)) < len(given):
            ap.error("--data-seed, --test-seed, --textured-test-seed and --calibrate-seed must differ")
        sets = [(train_dir, args.count, args.data_seed, args.scene, "train"),
                (test_dir, args.test_count, args.test_seed, "plain", "train")]
        # The prior shift is chosen on fresh rooms of the training distribution that are not plain: textured
        # ones, and with photo scenes in training, half textured and half photo scenes of the training images.
        calibrate_scene = "mixed" if args.photo > 0 else "textured"
        if args.calibrate_seed:
            calibrate_dir = work / f"calibrate-{calibrate_scene}-s{args.calibrate_seed}-n{args.test_count}-{args.size}px"
            sets.append((calibrate_dir, args.test_count, args.calibrate_seed, calibrate_scene, "train"))
        if args.textured_test_seed:
            textured_dir = work / f"test-textured-s{args.textured_test_seed}-n{args.test_count}-{args.size}px"
            sets.append((textured_dir, args.test_count, args.textured_test_seed, "textured", "test"))
        for d, n, s, scene, split in sets:
            if not (d / "labels.csv").is_file():
                if d == calibrate_dir and scene == "mixed":
                    render(args.anv1, d, n, args.size, s, scene, split, 0.5, 0.5, args.images)
                else:
                    render(args.anv1, d, n, args.size, s, scene, split, args.textured,
                           args.photo if d == train_dir else 0.0, args.images)
        dataset_info = {"source": "anv1 dataset", "count": args.count, "seed": args.data_seed, "scene": args.scene,
                        "split": "train", "test_count": args.test_count, "test_seed": args.test_seed,
                        "test_scene": "plain", "size": args.size,
                        "textured_fraction": args.textured if args.scene == "mixed" else None,
                        "photo_fraction": args.photo if args.scene == "mixed" else None,
                        "images": images_info(args.images) if args.images else None}
        if args.textured_test_seed:
            dataset_info.update(textured_test_count=args.test_count, textured_test_seed=args.textured_test_seed,
                                textured_test_scene="textured", textured_test_split="test",
                                held_out=HELD_OUT)
    else:
        train_dir, test_dir = pathlib.Path(args.data), pathlib.Path(args.test_data) if args.test_data else None
        dataset_info = {"source": "folder", "folder": str(train_dir),
                        "test_folder": str(test_dir) if test_dir else None}
    x_all, y_all = load_folder(train_dir, args.size)
    log(f"data: {len(y_all)} images, per class {torch.bincount(y_all, minlength=10).tolist()}")
    g_split = torch.Generator().manual_seed(args.seed * 1000003 + 17)
    order = torch.randperm(len(y_all), generator=g_split)
    n_val = max(1, int(round(len(y_all) * args.val_fraction)))
    val_idx, train_idx = order[:n_val], order[n_val:]
    x_tr, y_tr, x_val, y_val = x_all[train_idx], y_all[train_idx], x_all[val_idx], y_all[val_idx]
    dataset_info.update(train_size=len(y_tr), val_size=len(y_val))
    x_te = y_te = x_tt = y_tt = None
    if test_dir is not None:
        x_te, y_te = load_folder(test_dir, args.size)
        dataset_info["test_size"] = len(y_te)
    if args.anv1 and textured_dir is not None:
        x_tt, y_tt = load_folder(textured_dir, args.size)
        dataset_info["textured_test_size"] = len(y_tt)

    # Normalisation from the training part, per channel.
    xf = x_tr.float() / 255.0
    mean = xf.mean(dim=(0, 2, 3))
    std = xf.std(dim=(0, 2, 3)).clamp_min(1e-3)
    del xf

    # --- model
    net = lm.LocNet(width=args.width, input_size=args.size, fc=args.fc)
    n_params = sum(p.numel() for p in net.parameters())
    log(f"model: width {args.width}, channels {[c for c in lm.conv_channels(args.width) if c != 'M']}, "
        f"fc {args.fc}, {n_params} parameters")
    opt = torch.optim.Adam(net.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    steps_per_epoch = (len(y_tr) + args.batch - 1) // args.batch
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=args.lr, total_steps=args.epochs * steps_per_epoch,
                                                pct_start=0.15)
    g_aug = torch.Generator().manual_seed(args.seed * 7919 + 5)
    history = []
    for epoch in range(args.epochs):
        net.train()
        t0 = time.time()
        perm = torch.randperm(len(y_tr), generator=g_aug)
        loss_sum, correct = 0.0, 0
        for i in range(0, len(perm), args.batch):
            idx = perm[i:i + args.batch]
            xb = x_tr[idx].float() / 255.0
            if not args.no_augment:
                xb = augment(xb, g_aug, AUG_DEFAULTS)
            xb = (xb - mean[None, :, None, None]) / std[None, :, None, None]
            logits = net(xb)
            loss = F.cross_entropy(logits, y_tr[idx], label_smoothing=0.05)
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
            sched.step()
            loss_sum += loss.item() * len(idx)
            correct += (logits.argmax(1) == y_tr[idx]).sum().item()
        val_acc = (predict(net, x_val, mean, std) == y_val).float().mean().item()
        history.append({"epoch": epoch + 1, "loss": loss_sum / len(y_tr), "train_aug_acc": correct / len(y_tr),
                        "val_acc": val_acc, "seconds": time.time() - t0})
        log(f"epoch {epoch + 1}/{args.epochs}: loss {loss_sum / len(y_tr):.4f} train(aug) {correct / len(y_tr):.4f} "
            f"val {val_acc:.4f} ({time.time() - t0:.1f}s)")

    calibration = None
    if calibrate_dir is not None:
        calibration = calibrate_none(net, *load_folder(calibrate_dir, args.size), mean, std)
        calibration["seed"] = args.calibrate_seed
        calibration["scene"] = ("mixed: half textured, half photo scenes of the training images" if args.photo > 0
                                else "textured")
        log(f"none-logit bias {calibration['none_logit_bias']} on the calibration set: accuracy "
            f"{calibration['accuracy_before']:.4f} -> {calibration['accuracy_after']:.4f}")

    train_acc = (predict(net, x_tr, mean, std) == y_tr).float().mean().item()
    val_pred = predict(net, x_val, mean, std)
    val_acc = (val_pred == y_val).float().mean().item()
    test = textured_test = None
    if x_te is not None:
        test = test_metrics(predict(net, x_te, mean, std), y_te)
        log(f"fresh plain test set: accuracy {test['accuracy']:.4f} on {len(y_te)} images, "
            f"none recall {test['none_recall']:.4f}")
    if x_tt is not None:
        textured_test = test_metrics(predict(net, x_tt, mean, std), y_tt)
        log(f"fresh textured test set (held-out split): accuracy {textured_test['accuracy']:.4f} on {len(y_tt)} "
            f"images, none recall {textured_test['none_recall']:.4f}")
    log(f"train accuracy {train_acc:.4f}, validation accuracy {val_acc:.4f}")

    # --- export + check against torch with onnxruntime when it is importable (.venv), else onnx only
    onnx_path = out / "locnet.onnx"
    tmp_onnx = out / "locnet.onnx.tmp"
    ops = lm.export_onnx(net, tmp_onnx, args.size, opset=args.opset)
    os.replace(tmp_onnx, onnx_path)
    export_check = check_export(net, onnx_path, x_val[:64], mean, std)
    card = {
        "format": CARD_FORMAT,
        "model": "locnet.onnx",
        "sha256": lm.sha256_of(onnx_path),
        "classes": lm.CLASSES,
        "input": {"name": lm.INPUT_NAME, "width": args.size, "height": args.size, "channels": 3,
                  "channel_order": "RGB", "layout": "NCHW", "dtype": "float32", "scale": 1.0 / 255.0,
                  "mean": [round(float(v), 6) for v in mean], "std": [round(float(v), 6) for v in std],
                  "conversion": "x = (pixel / 255 - mean[c]) / std[c]; images of another size are resized with "
                                "INTER_AREA, gray is replicated to RGB, alpha is dropped"},
        "output": {"name": lm.OUTPUT_NAME, "kind": "softmax probabilities", "shape": ["batch", 10]},
        "architecture": {"family": "VGG16 (configuration D) with batch norm folded into the convolutions",
                         "width_multiplier": args.width,
                         "conv_channels": [c for c in lm.conv_channels(args.width) if c != "M"],
                         "fc": [args.fc, args.fc, 10], "dropout": 0.3, "parameters": n_params,
                         "onnx_opset": args.opset, "onnx_ops": ops},
        "dataset": dataset_info,
        "training": {"optimizer": "Adam", "lr": args.lr, "schedule": "one-cycle (cosine)",
                     "weight_decay": args.weight_decay, "epochs": args.epochs, "batch": args.batch,
                     "label_smoothing": 0.05, "seed": args.seed, "val_fraction": args.val_fraction,
                     "threads": args.threads, "augmentation": None if args.no_augment else AUG_DEFAULTS,
                     "torch": torch.__version__, "seconds": round(time.time() - t_start, 1),
                     "date": datetime.date.today().isoformat()},
        "metrics": {"train_accuracy": train_acc, "val_accuracy": val_acc, "fresh_test": test,
                    "fresh_textured_test": textured_test, "calibration": calibration,
                    "export_max_abs_diff": export_check},
        "history": history,
    }
    lm.write_card(out / "locnet.json", card)
    log(f"wrote {onnx_path} ({onnx_path.stat().st_size} bytes) and {out / 'locnet.json'}")
    if tmp:
        import shutil
        shutil.rmtree(tmp, ignore_errors=True)


def check_export(net, onnx_path, x_uint8, mean, std):
    """Max |torch - onnxruntime| on real inputs; refuses an export that disagrees."""
    try:
        import onnxruntime as ort
    except ImportError:
        log("export check: onnxruntime not importable (run tools/locnet/record_reference.py from .venv)")
        return None
    net.eval()
    x = normalise(x_uint8, mean, std)
    with torch.no_grad():
        ref = torch.softmax(net(x), 1).numpy()
    sess = ort.InferenceSession(str(onnx_path), providers=["CPUExecutionProvider"])
    got = sess.run([lm.OUTPUT_NAME], {lm.INPUT_NAME: x.numpy()})[0]
    diff = float(np.abs(ref - got).max())
    log(f"export check: max |torch - onnxruntime| = {diff:.2e}")
    if diff > 1e-4:
        raise SystemExit(f"train.py: exported model disagrees with torch by {diff}")
    return diff


if __name__ == "__main__":
    main()
