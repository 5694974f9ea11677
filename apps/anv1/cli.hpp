#pragma once
/// \file Conventions shared by every `anv1` subcommand: common options, usage errors (exit 2),
/// run folders, JSON output and a terminal-only progress display.

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace anv1::cli {

/// Bad usage found after parsing (a value out of range, a file of the wrong kind): exit code 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Adds --seed S.
void add_seed(CLI::App& app, std::uint64_t& seed);
/// Adds --threads T (0 = all cores); validated >= 0.
void add_threads(CLI::App& app, int& threads);
/// Adds --out DIR (required when `required`).
void add_out(CLI::App& app, std::string& out, bool required, const std::string& what = "output folder");

/// Threads to use for --threads T: T, or all hardware threads when T is 0.
int resolve_threads(int threads);

/// Makes `dir` ready for a new run: creates it, or refuses (UsageError) when it already holds a run
/// (a config.json) so that nothing of an earlier run is overwritten.
void prepare_new_run_dir(const std::filesystem::path& dir);

/// Writes `j` (pretty, 2 spaces) to `path` atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);
/// Reads a JSON file; throws std::runtime_error naming the file on a missing or malformed file.
nlohmann::json read_json(const std::filesystem::path& path);

/// Version string of this build.
std::string version();

/// A one-line progress display on stderr, drawn only when stderr is a terminal.
class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();
  /// Sets the work done and an optional status text (e.g. "best 1234").
  void update(long done, const std::string& status = "");
  /// Clears the line.
  void finish();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

 private:
  std::string label_;
  long total_;
  bool enabled_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace anv1::cli
