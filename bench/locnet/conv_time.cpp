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

int main(int argc, char** argv) {
  int threads = 1, iters = 100;
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if ((a == "--threads" || a == "--iters") && i + 1 < argc) {
      (a == "--threads" ? threads : iters) = std::stoi(argv[++i]);
    } else if (!a.empty() && a[0] != '-') {
      specs.push_back(a);
    } else {
      std::fprintf(stderr, "usage: bench_conv_time [--threads N] [--iters N] FILE:C:H:W ...\n");
      return 2;
    }
  }
  if (threads < 1 || iters < 1 || specs.empty()) {
    std::fprintf(stderr, "bench_conv_time: needs threads, iters >= 1 and at least one FILE:C:H:W\n");
    return 2;
  }
  cv::setNumThreads(threads);
  nlohmann::json times = nlohmann::json::object();
  try {
    for (const std::string& spec : specs) {
      // FILE:C:H:W, split from the right so that FILE may hold ':'.
      std::vector<int> dims;
      std::string file = spec;
      for (int k = 0; k < 3; ++k) {
        auto p = file.rfind(':');
        if (p == std::string::npos) throw std::runtime_error("expected FILE:C:H:W, got '" + spec + "'");
        dims.insert(dims.begin(), std::stoi(file.substr(p + 1)));
        file.resize(p);
      }
      cv::dnn::Net net = cv::dnn::readNetFromONNX(file);
      net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
      net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
      const int shape[] = {1, dims[0], dims[1], dims[2]};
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
      times[file] = best;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_conv_time: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n", nlohmann::json{{"opencv_ms", times}}.dump().c_str());
  return 0;
}
