#!/usr/bin/env python3
"""Smoke test of the LocNet benchmarks (not a timing test): bench_locnet and both modes of
bench/locnet/sweep.py run on a tiny grid, print the JSON they document, agree with themselves
(ratios, throughputs) and report OpenCV and onnxruntime outputs that match.

    .venv/bin/python tests/locnet/bench_smoke.py --bench build/bench/locnet/bench_locnet
"""
import argparse
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def run_json(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def check(cond, what):
    if not cond:
        sys.exit(f"bench_smoke: {what}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True)
    a = ap.parse_args()
    card = json.loads((ROOT / "models" / "locnet.json").read_text())
    py = sys.executable
    sweep = str(ROOT / "bench" / "locnet" / "sweep.py")

    b = run_json([a.bench, "--threads", "1", "--batches", "1,2", "--rounds", "2", "--iters", "4"])
    check([r["batch"] for r in b["results"]] == [1, 2], "bench_locnet: one result per batch")
    check(b["sha256"] == card["sha256"], "bench_locnet: timed another model than the card's")
    for r in b["results"]:
        check(len(r["opencv_rounds_ms"]) == 2 and len(r["onnxruntime_rounds_ms"]) == 2, "bench_locnet: rounds")
        check(r["max_abs_output_diff"] < 1e-4, f"bench_locnet: outputs differ by {r['max_abs_output_diff']}")
        check(r["opencv_best_round_ms"] == min(r["opencv_rounds_ms"]), "bench_locnet: best round")
        check(abs(r["ratio_opencv_over_onnxruntime"] - r["opencv_ms_per_image"] / r["onnxruntime_ms_per_image"])
              < 1e-9, "bench_locnet: ratio")
        check(r["within_1_3x"] == (r["opencv_ms_per_image"] <= 1.3 * r["onnxruntime_ms_per_image"]),
              "bench_locnet: within_1_3x")
    cf = b["classify_vs_forward_batch1"]
    check(len(cf["classify_rounds_ms"]) == 2 and len(cf["forward_rounds_ms"]) == 2, "bench_locnet: classify rounds")
    check(cf["classify_best_round_ms"] == min(cf["classify_rounds_ms"]), "bench_locnet: classify best round")
    check(cf["forward_best_round_ms"] == min(cf["forward_rounds_ms"]), "bench_locnet: forward best round")
    check(abs(cf["ratio_classify_over_forward_best"] - cf["classify_best_round_ms"] / cf["forward_best_round_ms"])
          < 1e-9, "bench_locnet: classify ratio")
    check(cf["classify_within_10pct_of_forward"] == (cf["classify_best_round_ms"] <= 1.1 * cf["forward_best_round_ms"]),
          "bench_locnet: classify_within_10pct_of_forward")

    s = run_json([py, sweep, "--bench", a.bench, "--widths", "0.03125,0.0625", "--sizes", "32", "--rounds", "1",
                  "--iters", "3"])
    check([(r["width"], r["size"]) for r in s["rows"]] == [(0.03125, 32), (0.0625, 32)], "sweep: one row per model")
    check(s["rows"][0]["channels"].startswith("4-4-4-4-8"), f"sweep: channels {s['rows'][0]['channels']}")
    check(s["rows"][0]["mmac"] < s["rows"][1]["mmac"], "sweep: the wider net must cost more")
    check(s["shipped_model"]["sha256"] == card["sha256"], "sweep: shipped row")
    for r in s["rows"] + [s["shipped_model"]]:
        check(r["max_abs_output_diff"] < 1e-4, "sweep: outputs differ")
        check(abs(r["ratio"] - r["opencv_ms"] / r["onnxruntime_ms"]) < 0.01 * r["ratio"], "sweep: ratio")
        check(abs(r["opencv_gmac_per_s"] - r["mmac"] / r["opencv_ms"]) <= 0.05 * r["opencv_gmac_per_s"] + 0.1,
              "sweep: throughput")
    check(s["any_within_target"] == any(r["ratio"] <= 1.3 for r in s["rows"]), "sweep: any_within_target")

    c = run_json([py, sweep, "--bench", a.bench, "--conv-shapes", "--sides", "8,16", "--channel-pairs", "3:8,32:32",
                  "--rounds", "2", "--iters", "3"])
    check([(r["side"], r["in"], r["out"]) for r in c["rows"]] == [(8, 3, 8), (8, 32, 32), (16, 3, 8), (16, 32, 32)],
          "conv-shapes: one row per shape")
    check(c["rows"][3]["mmac"] == round(16 * 16 * 32 * 32 * 9 / 1e6, 3), "conv-shapes: MACs")
    check(c["layers_of_1_mmac_or_more"]["count"] == 1, "conv-shapes: 1-MMAC layers")
    print("bench_smoke: ok")


if __name__ == "__main__":
    main()
