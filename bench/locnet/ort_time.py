#!/usr/bin/env python3
"""onnxruntime half of bench_locnet: times the same model on the same input tensor with the same
thread count, prints one JSON line, and writes its outputs so that the C++ side can compare them.
Run by bench_locnet (with .venv/bin/python); usable alone:
    .venv/bin/python bench/locnet/ort_time.py --model models/locnet.onnx --input x.f32 --batch 8 --threads 1
"""
import argparse
import json
import time

import numpy as np
import onnxruntime as ort


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", required=True)
    ap.add_argument("--input", required=True, help="float32 NCHW tensor, raw little-endian")
    ap.add_argument("--output", help="write the outputs here (raw float32)")
    ap.add_argument("--batch", type=int, required=True)
    ap.add_argument("--size", type=int, default=64)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--iters", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=20)
    ap.add_argument("--input-name", default="image")
    ap.add_argument("--output-name", default="probs")
    a = ap.parse_args()
    x = np.fromfile(a.input, dtype="<f4").reshape(a.batch, 3, a.size, a.size)
    so = ort.SessionOptions()
    so.intra_op_num_threads = a.threads
    so.inter_op_num_threads = 1
    so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
    sess = ort.InferenceSession(a.model, so, providers=["CPUExecutionProvider"])
    feed = {a.input_name: x}
    for _ in range(a.warmup):
        out = sess.run([a.output_name], feed)[0]
    t = time.perf_counter()
    for _ in range(a.iters):
        sess.run([a.output_name], feed)
    secs = time.perf_counter() - t
    if a.output:
        out.astype("<f4").tofile(a.output)
    print(json.dumps({"ms_per_image": secs / a.iters / a.batch * 1e3, "iters": a.iters, "batch": a.batch,
                      "threads": a.threads, "onnxruntime": ort.__version__,
                      "graph_optimization": "ORT_ENABLE_ALL (default)"}))


if __name__ == "__main__":
    main()
