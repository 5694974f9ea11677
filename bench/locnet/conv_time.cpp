// bench_conv_time: milliseconds per forward pass of single-layer ONNX models (one 3x3 convolution +
// ReLU each, written by bench/locnet/sweep.py --conv-shapes) through OpenCV DNN with LocNet's settings.
// sweep.py times the same files in onnxruntime and interleaves the rounds; this tool only measures.
//
//   bench_conv_time [--threads 1] [--iters 100] FILE:C:H:W ...
// Prints one JSON object: {"opencv_ms": {FILE: best-of-3 ms, ...}}.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "bench_args.hpp"

namespace {
// One model to time: FILE:C:H:W.
struct Spec {
  std::string file;
  int dims[3];
};
}  // namespace

int main(int argc, char** argv) {
  const char* usage = "usage: bench_conv_time [--threads N] [--iters N] FILE:C:H:W ...\n";
  if (anv1::bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int threads = 1, iters = 100;
  std::vector<Spec> specs;
  try {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if ((a == "--threads" || a == "--iters") && i + 1 < argc) {
        (a == "--threads" ? threads : iters) = anv1::bench::int_arg(a, argv[++i], 1);
      } else if (!a.empty() && a[0] != '-') {
        // FILE:C:H:W, split from the right so that FILE may hold ':'.
        Spec s{a, {}};
        for (int k = 2; k >= 0; --k) {
          const auto p = s.file.rfind(':');
          if (p == std::string::npos) throw anv1::bench::UsageError("expected FILE:C:H:W, got '" + a + "'");
          s.dims[k] = anv1::bench::int_arg("C, H and W of '" + a + "'", s.file.substr(p + 1), 1);
          s.file.resize(p);
        }
        specs.push_back(s);
      } else {
        std::fprintf(stderr, "%s", usage);
        return 2;
      }
    }
    if (specs.empty()) throw anv1::bench::UsageError("needs at least one FILE:C:H:W");
  } catch (const anv1::bench::UsageError& e) {
    std::fprintf(stderr, "bench_conv_time: %s\n", e.what());
    return 2;
  }
  cv::setNumThreads(threads);
  nlohmann::json times = nlohmann::json::object();
  try {
    for (const Spec& spec : specs) {
      cv::dnn::Net net = cv::dnn::readNetFromONNX(spec.file);
      net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
      net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
      const int shape[] = {1, spec.dims[0], spec.dims[1], spec.dims[2]};
      cv::Mat x(4, shape, CV_32F);
      cv::randn(x, 0.0, 1.0);
      for (int w = 0; w < 20; ++w) {
        net.setInput(x);
        net.forward();
      }
      double best = 1e30;
      for (int r = 0; r < 3; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < iters; ++k) {
          net.setInput(x);
          net.forward();
        }
        double ms = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3 / iters;
        best = std::min(best, ms);
      }
      times[spec.file] = best;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_conv_time: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", nlohmann::json{{"opencv_ms", times}}.dump().c_str());
  return 0;
}
