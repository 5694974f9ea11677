#pragma once
/// \file `anv1 center`: the object-centering experiment, as plain library code the CLI and
/// `anv1 reproduce` call.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace anv1::cli {

/// Every option of `anv1 center`.
struct CenterOptions {
  std::string robot = "sim";       ///< "sim" or tcp://host:port (a NAO, or `anv1 nao sim`)
  std::string start = "left";
  std::uint64_t seed = 1;
  int pop = 15;
  int hidden = 10;
  int episodes = 5;
  int max_generations = 50;
  int converge_count = 7;          ///< stop when this many score the maximum
  double increment_deg = 15.0;       ///< about one column of the 47.6 deg view: one move takes the object from the
                                    ///< middle of a side column to the middle of the centre column
  std::string perception = "locnet";
  std::string judge = "auto";
  std::string reward = "center";
  std::string model;               ///< LocNet card; empty = the shipped models/locnet.json
  int image_size = 64;             ///< simulator camera, pixels (square)
  int threads = 0;
  std::string out;
  std::string resume;
  bool quiet = false;              ///< no line on stdout (reproduce collects the summaries)
};

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
/// Throws UsageError / std::invalid_argument for bad options before anything is written.
nlohmann::json run_center(const CenterOptions& options);

}  // namespace anv1::cli
