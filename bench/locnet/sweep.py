#!/usr/bin/env python3
"""Where OpenCV 4.6 DNN stands against onnxruntime across LocNet's design space: for each width
multiplier and input size it exports a randomly initialised LocNet (the same VGG16 layout and exporter
as tools/locnet/train.py, batch norm folded), writes a card for it, and runs bench_locnet on it
(OpenCV and onnxruntime on the same model, input and thread count, rounds interleaved). Prints one
JSON object with a row per model: milliseconds per image for both, the ratio, and each runtime's
throughput in GMAC/s (multiply-accumulates of the convolutions and fully-connected layers).

    .venv/bin/python bench/locnet/sweep.py [--bench build/bench/locnet/bench_locnet] [--threads 1]
        [--widths 0.03125,0.0625,0.125,0.25] [--sizes 32,64,96] [--rounds 5] [--keep DIR]

With --conv-shapes it times single 3x3 convolutions + ReLU instead (the layers LocNet is made of), for
every side x (in, out) channel pair in --sides / --channel-pairs, OpenCV through bench_conv_time and
onnxruntime in this process, rounds interleaved: where, if anywhere, OpenCV's convolution keeps up.

Run time: about 1-2 minutes for either default grid on one thread. Timing does not depend on the
weights, so random ones stand in for trained ones; the shipped model's row comes from bench_locnet.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools" / "locnet"))


def macs_of(net, size):
    """Multiply-accumulates of one forward pass (convolutions and Linear layers; pooling excluded)."""
    import torch.nn as nn
    total, side = 0, size
    for m in net.features:
        if isinstance(m, nn.Conv2d):
            total += side * side * m.in_channels * m.out_channels * m.kernel_size[0] * m.kernel_size[1]
        elif isinstance(m, nn.MaxPool2d):
            side //= 2
    for m in net.classifier:
        if isinstance(m, nn.Linear):
            total += m.in_features * m.out_features
    return total


def make_model(width, size, fc, folder, shipped_card):
    import torch
    import torch.nn as nn
    import locnet_model as lm
    torch.manual_seed(0)
    net = lm.LocNet(width=width, input_size=size, fc=fc)
    for m in net.modules():
        # Variance-preserving weights keep the activations of 13 ReLU layers far from denormals, which
        # would slow both runtimes down for a reason a trained model does not have.
        if isinstance(m, (nn.Conv2d, nn.Linear)):
            nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
    net.eval()
    stem = f"sweep_w{width:g}_s{size}"
    onnx_path = folder / f"{stem}.onnx"
    lm.export_onnx(net, onnx_path, size)
    card = {k: shipped_card[k] for k in ("format", "classes", "output")}
    card["input"] = dict(shipped_card["input"], width=size, height=size)
    card.update(model=onnx_path.name, sha256=lm.sha256_of(onnx_path),
                about="bench/locnet/sweep.py: random weights, timing only")
    card_path = folder / f"{stem}.json"
    lm.write_card(card_path, card)
    channels = [c for c in lm.conv_channels(width) if c != "M"]
    params = sum(p.numel() for p in net.parameters())
    return card_path, channels, params, macs_of(net, size)


def run_bench(bench, card, threads, rounds, iters):
    out = subprocess.run([str(bench), "--card", str(card), "--threads", str(threads), "--batches", "1",
                          "--rounds", str(rounds), "--iters", str(iters)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def row(result, macs):
    r = result["results"][0]
    cv, ort = r["opencv_ms_per_image"], r["onnxruntime_ms_per_image"]
    return {"opencv_ms": round(cv, 4), "onnxruntime_ms": round(ort, 4), "ratio": round(cv / ort, 3),
            "ratio_of_best_rounds": round(r["ratio_of_best_rounds"], 3),
            "opencv_gmac_per_s": round(macs / cv / 1e6, 1), "onnxruntime_gmac_per_s": round(macs / ort / 1e6, 1),
            "max_abs_output_diff": r["max_abs_output_diff"]}


def conv_shapes(a):
    import numpy as np
    import onnxruntime as ort
    import torch
    import torch.nn as nn
    tool = pathlib.Path(a.bench).with_name("bench_conv_time")
    if not tool.is_file():
        sys.exit(f"sweep.py: {tool} is not built (cmake --build build --target bench_conv_time)")
    sides = [int(s) for s in a.sides.split(",")]
    pairs = [tuple(int(c) for c in p.split(":")) for p in a.channel_pairs.split(",")]
    so = ort.SessionOptions()
    so.intra_op_num_threads = a.threads
    so.inter_op_num_threads = 1
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(a.keep or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        models = []
        torch.manual_seed(0)
        for side in sides:
            for cin, cout in pairs:
                path = folder / f"conv_{side}_{cin}_{cout}.onnx"
                m = nn.Sequential(nn.Conv2d(cin, cout, 3, padding=1), nn.ReLU()).eval()
                torch.onnx.export(m, torch.zeros(1, cin, side, side), str(path), opset_version=11,
                                  input_names=["x"], output_names=["y"])
                models.append((path, side, cin, cout))
        sessions = {str(p): ort.InferenceSession(str(p), so, providers=["CPUExecutionProvider"])
                    for p, *_ in models}
        cv_ms = {str(p): [] for p, *_ in models}
        ort_ms = {str(p): [] for p, *_ in models}
        for _ in range(a.rounds):
            out = subprocess.run([str(tool), "--threads", str(a.threads), "--iters", str(a.iters)] +
                                 [f"{p}:{cin}:{side}:{side}" for p, side, cin, _ in models],
                                 check=True, capture_output=True, text=True).stdout
            for k, v in json.loads(out)["opencv_ms"].items():
                cv_ms[k].append(v)
            for p, side, cin, _ in models:
                sess = sessions[str(p)]
                x = {"x": np.random.default_rng(0).standard_normal((1, cin, side, side), dtype=np.float32)}
                for _ in range(20):
                    sess.run(None, x)
                best = 1e30
                for _ in range(3):
                    t = time.perf_counter()
                    for _ in range(a.iters):
                        sess.run(None, x)
                    best = min(best, (time.perf_counter() - t) * 1e3 / a.iters)
                ort_ms[str(p)].append(best)
        rows = []
        for p, side, cin, cout in models:
            cv, o = statistics.median(cv_ms[str(p)]), statistics.median(ort_ms[str(p)])
            macs = side * side * cin * cout * 9
            rows.append({"side": side, "in": cin, "out": cout, "mmac": round(macs / 1e6, 3),
                         "opencv_ms": round(cv, 4), "onnxruntime_ms": round(o, 4), "ratio": round(cv / o, 3),
                         "opencv_gmac_per_s": round(macs / cv / 1e6, 1),
                         "onnxruntime_gmac_per_s": round(macs / o / 1e6, 1)})
    big = [r for r in rows if r["mmac"] >= 1.0]
    print(json.dumps({
        "bench": "locnet_conv_shapes",
        "threads": a.threads,
        "reference": "onnxruntime on the same model, input and thread count, measured in the same run",
        "statistic": "median over rounds of the best of 3 timing loops; rounds alternate the runtimes",
        "note": "onnxruntime's times include its Python call (a few us), which favours OpenCV on tiny layers",
        "onnxruntime": ort.__version__,
        "rows": rows,
        "layers_of_1_mmac_or_more": {"count": len(big),
                                     "lowest_ratio": min((r["ratio"] for r in big), default=None),
                                     "opencv_best_gmac_per_s": max((r["opencv_gmac_per_s"] for r in big), default=None),
                                     "onnxruntime_best_gmac_per_s": max((r["onnxruntime_gmac_per_s"] for r in big),
                                                                        default=None)},
    }, indent=2))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bench", default=str(ROOT / "build" / "bench" / "locnet" / "bench_locnet"))
    ap.add_argument("--card", default=str(ROOT / "models" / "locnet.json"), help="the shipped model's card")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--widths", default="0.03125,0.0625,0.125,0.25")
    ap.add_argument("--sizes", default="32,64,96")
    ap.add_argument("--fc", type=int, default=128)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--iters", type=int, default=100)
    ap.add_argument("--keep", help="write the generated models here instead of a temporary folder")
    ap.add_argument("--conv-shapes", action="store_true", help="time single 3x3 convolutions instead")
    ap.add_argument("--sides", default="8,16,32,64", help="with --conv-shapes: input sides")
    ap.add_argument("--channel-pairs", default="3:8,3:32,8:8,16:16,32:32,64:64,128:128,256:256,32:64,64:128",
                    help="with --conv-shapes: in:out channel pairs")
    a = ap.parse_args()
    if a.conv_shapes:
        return conv_shapes(a)
    bench = pathlib.Path(a.bench)
    if not bench.is_file():
        sys.exit(f"sweep.py: {bench} is not built (cmake --build build --target bench_locnet)")
    shipped = json.loads(pathlib.Path(a.card).read_text())
    widths = [float(w) for w in a.widths.split(",")]
    sizes = [int(s) for s in a.sizes.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(a.keep or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for size in sizes:
            for width in widths:
                card, channels, params, macs = make_model(width, size, a.fc, folder, shipped)
                res = run_bench(bench, card, a.threads, a.rounds, a.iters)
                rows.append(dict({"width": width, "size": size, "channels": "-".join(map(str, channels)),
                                  "parameters": params, "mmac": round(macs / 1e6, 2)}, **row(res, macs)))
                print(f"sweep: width {width:g} size {size}: ratio {rows[-1]['ratio']}", file=sys.stderr)
        import locnet_model as lm
        arch = shipped["architecture"]
        ship_net = lm.LocNet(width=arch["width_multiplier"], input_size=shipped["input"]["width"],
                             fc=arch["fc"][0])
        ship_macs = macs_of(ship_net, shipped["input"]["width"])
        res = run_bench(bench, a.card, a.threads, a.rounds, a.iters)
        ship_row = dict({"width": arch["width_multiplier"], "size": shipped["input"]["width"],
                         "sha256": shipped["sha256"], "mmac": round(ship_macs / 1e6, 2)}, **row(res, ship_macs))
    best = min(rows, key=lambda r: r["ratio"])
    print(json.dumps({
        "bench": "locnet_sweep",
        "threads": a.threads,
        "reference": "onnxruntime on the same model, input and thread count, measured in the same run",
        "opencv_settings": res["opencv_settings"],
        "onnxruntime": res["results"][0]["onnxruntime"],
        "target": "OpenCV within 1.3x of onnxruntime",
        "rows": rows,
        "shipped_model": ship_row,
        "lowest_ratio": {"width": best["width"], "size": best["size"], "ratio": best["ratio"]},
        "any_within_target": any(r["ratio"] <= 1.3 for r in rows),
        "any_within_target_on_best_rounds": any(r["ratio_of_best_rounds"] <= 1.3 for r in rows),
    }, indent=2))


if __name__ == "__main__":
    main()
