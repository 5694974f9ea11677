#pragma once
// What every robustness case needs: run the real CLI, read what it said, and prove that nothing the
// user had was changed (a hash of a folder before and after).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "anv1/core/binary.hpp"
#include "anv1/core/files.hpp"

namespace anv1::robustness {

namespace fs = std::filesystem;

/// What one CLI run did.
struct CliResult {
  int code = -1;        ///< exit code; 128 + N when killed by signal N
  std::string out, err;
};

/// A scratch folder for one case, created empty under the build tree and removed afterwards.
struct Scratch {
  fs::path path;
  Scratch() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "robustness" /
           (std::string(info->test_suite_name()) + "." + info->name() + "." + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() { fs::remove_all(path); }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
};

/// Runs `<launcher>anv1 <args>` through the shell (args are shell words), stdin from `stdin_file`.
inline CliResult run_cli_launched(const std::string& launcher, const std::string& args, const std::string& stdin_file) {
  static int calls = 0;
  const fs::path dir = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "robustness_io";
  fs::create_directories(dir);
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const std::string o = (dir / ("out_" + tag)).string(), e = (dir / ("err_" + tag)).string();
  const std::string cmd =
      launcher + "'" + ANV1_CLI + "' " + args + " >'" + o + "' 2>'" + e + "' <'" + stdin_file + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.code = 128 + WTERMSIG(status);
  r.out = read_file(o);
  r.err = read_file(e);
  fs::remove(o);
  fs::remove(e);
  return r;
}

/// Runs `anv1 <args>` through the shell (args are shell words), stdin from /dev/null unless `stdin_file`.
inline CliResult run_cli(const std::string& args, const std::string& stdin_file = "/dev/null") {
  return run_cli_launched("", args, stdin_file);
}

/// run_cli as user nobody when the tests run as root, whom a read-only folder does not stop (the
/// shell that redirects the output stays root).
inline CliResult run_cli_as_user(const std::string& args) {
  return run_cli_launched(::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "", args,
                          "/dev/null");
}

/// Lines in `s` (a last line without '\n' counts).
inline int line_count(const std::string& s) {
  int n = static_cast<int>(std::count(s.begin(), s.end(), '\n'));
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

/// The lines of stderr that report what went wrong: every "anv1: ..." line except the notices a run
/// prints on its way (warnings, and that it will not prompt without a terminal). Progress lines, which
/// a run prints on stderr when it is not a terminal, do not start with "anv1:".
inline std::vector<std::string> diagnostic_lines(const std::string& err) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < err.size()) {
    std::size_t end = err.find('\n', start);
    if (end == std::string::npos) end = err.size();
    const std::string line = err.substr(start, end - start);
    const bool notice = line.rfind("anv1: warning:", 0) == 0 || line.rfind("anv1: stdin is not a terminal", 0) == 0;
    if (line.rfind("anv1:", 0) == 0 && !notice) out.push_back(line);
    start = end + 1;
  }
  return out;
}

/// The run failed with `code` and reported it in exactly one line on stderr that contains `words`.
inline void expect_one_line_error(const CliResult& r, int code, const std::string& words) {
  EXPECT_EQ(r.code, code) << "stderr: " << r.err;
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << "stderr: " << r.err;
  EXPECT_NE(lines[0].find(words), std::string::npos) << "stderr: " << r.err << "\nwanted: " << words;
}

/// A run's JSON file (config.json, summary.json), parsed.
inline nlohmann::json json_of(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }

/// A generations.csv without its last (wall-clock seconds) column, which no rerun reproduces.
inline std::string csv_without_seconds(const fs::path& p) {
  std::string in = read_file(p), out;
  std::size_t start = 0;
  while (start < in.size()) {
    std::size_t end = in.find('\n', start);
    if (end == std::string::npos) end = in.size();
    const std::string line = in.substr(start, end - start);
    out += line.substr(0, line.rfind(',')) + "\n";
    start = end + 1;
  }
  return out;
}

/// A hash of every path, type, size and content below `root` (empty string for a missing root).
inline std::string tree_hash(const fs::path& root) {
  if (!fs::exists(root)) return "";
  std::vector<std::string> entries;
  if (fs::is_regular_file(root)) {
    entries.push_back("file:" + read_file(root));
  } else {
    for (const auto& e : fs::recursive_directory_iterator(root)) {
      const std::string rel = fs::relative(e.path(), root).string();
      if (e.is_regular_file()) entries.push_back("f " + rel + " " + read_file(e.path()));
      else if (e.is_directory()) entries.push_back("d " + rel);
      else entries.push_back("o " + rel);
    }
  }
  std::sort(entries.begin(), entries.end());
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const auto& s : entries) h = fnv1a64(s.data(), s.size() + 1, h);
  return std::to_string(h) + "/" + std::to_string(entries.size());
}

}  // namespace anv1::robustness
