// bench_locnet: milliseconds per image for LocNet through OpenCV DNN (this library) and through
// onnxruntime (the reference, via bench/locnet/ort_time.py in .venv) on the same model, the same input
// tensor and the same thread count, measured in the same run, rounds interleaved so that load from
// other processes hits both alike. Prints one JSON object; also checks that both give the same outputs.
//
//   bench_locnet [--card models/locnet.json] [--threads 1] [--batches 1,8,32] [--iters 200] [--rounds 5]
//                [--python .venv/bin/python]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

#include "anv1/locnet/locnet.hpp"
#include "bench_args.hpp"
#include "bench_stats.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using anv1::bench::median;

std::string run_capture(const std::string& cmd) {
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run: " + cmd);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int rc = ::pclose(p);
  if (rc != 0) throw std::runtime_error("failed (" + std::to_string(rc) + "): " + cmd + "\n" + out);
  return out;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::vector<float> read_f32(const fs::path& p, std::size_t n) {
  std::vector<float> v(n);
  std::ifstream in(p, std::ios::binary);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(float)));
  if (!in) throw std::runtime_error("short read of " + p.string());
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path src = ANV1_SOURCE_DIR;
  fs::path card = src / "models" / "locnet.json";
  fs::path python = src / ".venv" / "bin" / "python";
  fs::path script = src / "bench" / "locnet" / "ort_time.py";
  const char* usage =
      "usage: bench_locnet [--card F] [--threads N] [--batches 1,8] [--iters N] [--rounds N] [--python P]\n";
  if (anv1::bench::wants_help(argc, argv)) {
    std::printf("%s", usage);
    return 0;
  }
  int threads = 1, iters = 200, rounds = 5;
  std::vector<int> batches = {1, 8, 32};
  try {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      auto next = [&]() -> std::string {
        if (i + 1 >= argc) throw anv1::bench::UsageError(a + " needs a value");
        return argv[++i];
      };
      if (a == "--card") card = next();
      else if (a == "--threads") threads = anv1::bench::int_arg("--threads", next(), 1);
      else if (a == "--iters") iters = anv1::bench::int_arg("--iters", next(), 1);
      else if (a == "--rounds") rounds = anv1::bench::int_arg("--rounds", next(), 1);
      else if (a == "--python") python = next();
      else if (a == "--batches") {
        batches.clear();
        std::stringstream ss(next());
        for (std::string t; std::getline(ss, t, ',');) batches.push_back(anv1::bench::int_arg("a --batches size", t, 1));
        if (batches.empty()) throw anv1::bench::UsageError("--batches needs at least one batch size");
      } else {
        std::fprintf(stderr, "%s", usage);
        return 2;
      }
    }
  } catch (const anv1::bench::UsageError& e) {
    std::fprintf(stderr, "bench_locnet: %s\n", e.what());
    return 2;
  }
  try {
    anv1::locnet::LocNetConfig cfg;
    cfg.card = card;
    cfg.threads = threads;
    anv1::locnet::LocNet net(cfg);
    const auto& c = net.card();
    const std::size_t per = static_cast<std::size_t>(3) * c.width * c.height;
    fs::path tmp = fs::temp_directory_path() / ("anv1-bench-locnet-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    std::mt19937 rng(12345);
    std::normal_distribution<float> nd(0.f, 1.f);
    json results = json::array();
    bool all_within = true;
    for (int batch : batches) {
      std::vector<float> x(per * static_cast<std::size_t>(batch));
      for (float& v : x) v = nd(rng);
      fs::path in = tmp / "x.f32", out = tmp / "y.f32";
      std::ofstream(in, std::ios::binary).write(reinterpret_cast<const char*>(x.data()),
                                                static_cast<std::streamsize>(x.size() * sizeof(float)));
      std::vector<float> y;
      for (int w = 0; w < 20; ++w) y = net.forward(x, batch);  // warm-up: allocations, caches
      std::vector<double> cv_ms, ort_ms;
      std::string ort_version;
      const int it = std::max(10, iters / batch);
      for (int r = 0; r < rounds; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k < it; ++k) y = net.forward(x, batch);
        double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        cv_ms.push_back(secs * 1e3 / it / batch);
        std::string cmd = quote(python.string()) + " " + quote(script.string()) + " --model " +
                          quote(c.model_path.string()) + " --input " + quote(in.string()) + " --output " +
                          quote(out.string()) + " --batch " + std::to_string(batch) + " --size " +
                          std::to_string(c.width) + " --threads " + std::to_string(threads) + " --iters " +
                          std::to_string(it) + " --input-name " + c.input_name + " --output-name " + c.output_name;
        json o = json::parse(run_capture(cmd));
        ort_ms.push_back(o["ms_per_image"].get<double>());
        ort_version = o["onnxruntime"].get<std::string>();
      }
      auto ref = read_f32(out, static_cast<std::size_t>(batch) * anv1::kNumCells);
      double diff = 0;
      for (std::size_t k = 0; k < ref.size(); ++k) diff = std::max(diff, std::abs(double(ref[k]) - y[k]));
      double a = median(cv_ms), b = median(ort_ms);
      // The fastest round of each: what the runtime does when nothing else takes the core.
      double a_best = *std::min_element(cv_ms.begin(), cv_ms.end());
      double b_best = *std::min_element(ort_ms.begin(), ort_ms.end());
      bool within = a <= 1.3 * b;
      all_within = all_within && within;
      results.push_back({{"batch", batch},
                         {"opencv_ms_per_image", a},
                         {"onnxruntime_ms_per_image", b},
                         {"ratio_opencv_over_onnxruntime", a / b},
                         {"within_1_3x", within},
                         {"opencv_best_round_ms", a_best},
                         {"onnxruntime_best_round_ms", b_best},
                         {"ratio_of_best_rounds", a_best / b_best},
                         {"opencv_rounds_ms", cv_ms},
                         {"onnxruntime_rounds_ms", ort_ms},
                         {"max_abs_output_diff", diff},
                         {"onnxruntime", ort_version}});
    }
    // The whole classify() path (preprocessing from an 8-bit RGB image included) against the bare
    // forward pass on that image's own network input, batch 1: the same input, the same statistic
    // (fastest and median of interleaved rounds), so that the difference is classify()'s own cost.
    anv1::Image img(c.width, c.height, 3);
    for (std::size_t k = 0; k < img.data.size(); ++k) img.data[k] = static_cast<std::uint8_t>(k * 31);
    const std::vector<float> x1 = net.preprocess(img);
    for (int w = 0; w < 20; ++w) {
      net.classify(img);
      (void)net.forward(x1, 1);
    }
    std::vector<double> classify_rounds, forward_rounds;
    for (int r = 0; r < rounds; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < iters; ++k) (void)net.forward(x1, 1);
      forward_rounds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3 /
                               iters);
      t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < iters; ++k) (void)net.classify(img);
      classify_rounds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() * 1e3 /
                                iters);
    }
    const double classify_best = *std::min_element(classify_rounds.begin(), classify_rounds.end());
    const double forward_best = *std::min_element(forward_rounds.begin(), forward_rounds.end());
    const json classify_json = {
        {"input", "one 8-bit RGB image of the network's size; forward gets its preprocessed floats"},
        {"statistic", "fastest and median of interleaved rounds (forward round, then classify round)"},
        {"iters_per_round", iters},
        {"classify_best_round_ms", classify_best},
        {"forward_best_round_ms", forward_best},
        {"ratio_classify_over_forward_best", classify_best / forward_best},
        {"classify_median_ms", median(classify_rounds)},
        {"forward_median_ms", median(forward_rounds)},
        {"ratio_classify_over_forward_median", median(classify_rounds) / median(forward_rounds)},
        {"classify_within_10pct_of_forward", classify_best <= 1.1 * forward_best},
        {"classify_rounds_ms", classify_rounds},
        {"forward_rounds_ms", forward_rounds}};
    fs::remove_all(tmp);
    json j = {{"bench", "locnet"},
              {"model", c.model_path.string()},
              {"sha256", c.sha256},
              {"input", std::to_string(c.width) + "x" + std::to_string(c.height) + "x3"},
              {"threads", threads},
              {"hardware_threads", std::thread::hardware_concurrency()},
              {"opencv_settings", "DNN_BACKEND_OPENCV, DNN_TARGET_CPU, fusion on, cv::setNumThreads(threads)"},
              {"reference", "onnxruntime CPUExecutionProvider, intra_op_num_threads = threads, default graph optimisation"},
              {"statistic",
               "median over rounds (ratio, within_1_3x) and fastest round; rounds alternate OpenCV and onnxruntime"},
              {"rounds", rounds},
              {"results", results},
              {"classify_vs_forward_batch1", classify_json},
              {"target", "OpenCV within 1.3x of onnxruntime"},
              {"all_within_target", all_within}};
    std::printf("%s\n", j.dump(2).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_locnet: %s\n", e.what());
    return 1;
  }
  return 0;
}
