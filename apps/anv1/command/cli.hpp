#pragma once
/// \file Conventions shared by every `anv1` subcommand: common options, usage errors (exit 2),
/// library settings errors named by the user's flag, the one rule for output paths (never overwrite),
/// run folders, JSON output and progress on stderr.
///
/// Each value is checked once. A value the library takes is checked by the library config it lands in
/// (anv1::ConfigError, "<Config.field> must be <requirement>, got <value>"); the command runs under
/// naming_flags with its table from field to flag, so that the user reads "--pop must be in
/// 2..1000000, got 1". A value only the CLI uses is checked by the command, in the same words
/// (require_in("--seeds", ...) from anv1/core/validate.hpp). Both exit 2, before anything is written.
/// Exit codes: 2 = bad usage or bad input named by the user (UsageError, ConfigError, a parse error),
/// 1 = failure at run time (any other exception, a library's std::invalid_argument included).

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace anv1::cli {

/// Bad usage found after parsing that is no setting's range (a file of the wrong kind, --out with
/// --resume): exit code 2. A value out of range is an anv1::ConfigError (also exit 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The flag that sets each library field, for one command: {"Anv1Config.population", "--pop"}, ...
using FlagNames = std::map<std::string, std::string>;

/// Runs `command`. A ConfigError about a field in `flags` leaves as the same ConfigError about the flag
/// ("Anv1Config.population must be in 2..1000000, got 1" -> "--pop must be in 2..1000000, got 1");
/// every other exception leaves as it came.
void naming_flags(const FlagNames& flags, const std::function<void()>& command);

/// What the check of `flag` requires, as it says when it refuses a value (e.g. "in 2..1000000"), for
/// --help: `refuse` runs the command's checks (and nothing else: no run, no write) with a bad value for
/// `flag`. So the help states the one check's range rather than a copy of it. Empty when `refuse` does
/// not fail with a "<flag> must be R, got V" error (after `flags`).
std::string requirement_of(const FlagNames& flags, const std::string& flag, const std::function<void()>& refuse);
/// `help` followed by "; must be <requirement>" (nothing when the requirement is empty).
std::string with_requirement(const std::string& help, const std::string& requirement);

/// Adds option `flag` bound to the unsigned 64-bit `value`. Only decimal digits in 0..2^64-1 are taken:
/// "-5" (which CLI11 would wrap to 2^64-5) and values >= 2^64 (which it would clamp to 2^64-1) are a
/// ConfigError, "--seed must be a whole number in 0..18446744073709551615, got '-5'" (exit 2).
CLI::Option* add_u64_option(CLI::App& app, const std::string& flag, std::uint64_t& value, const std::string& help);

/// The one line that main prints for a CLI11 parse error: an unknown command named as such ("unknown
/// command 'foo' for 'anv1'; commands: flappy, ..."), a missing command with the choices, a value of the
/// wrong type as "<flag> must be an integer, got 'abc'"; CLI11's own words otherwise.
std::string parse_error_message(const CLI::App& root, const CLI::ParseError& e, const std::vector<std::string>& args);
/// Adds --threads T (0 = all cores). Its help states the cap the command's library check enforces on T
/// ("0 or in 1..1024"): `requirement` (what requirement_of finds for --threads), by default the
/// ThreadPool's, which the evolution commands run on.
CLI::Option* add_threads(CLI::App& app, int& threads, const std::string& requirement = "");

/// The flags given on the command line (CLI11 counted them), by their long name ("--pop").
std::set<std::string> given_flags(const CLI::App& app);

/// Threads to use for --threads T: T, or all hardware threads when T is 0. A negative T is a
/// ConfigError naming --threads; the upper bound is the library's (EvolutionConfig, ThreadPool, ...).
int resolve_threads(int threads);

/// Checks a robot's address given by `flag` (tcp://host:port or tcps://host:port): a UsageError
/// "<flag>: expected a URL of the form tcp://host:port or tcps://host:port, got 'x'" otherwise, so that
/// the user's bad address exits 2 while the library's std::invalid_argument (an internal invariant)
/// exits 1.
void check_robot_url(const std::string& flag, const std::string& url);

/// Checks --ca `file` before anything connects: a UsageError unless it is a readable file and the
/// robot's `url` (given by `url_flag`) is tcps:// (a CA file verifies nothing over tcp://). Whether it
/// holds certificates, OpenSSL says when the client loads it (a ConfigError naming --ca).
void check_ca_file(const std::string& file, const std::string& url, const std::string& url_flag);

/// Requires the seeds first, first + 1, ..., first + count - 1 (count >= 1) to be distinct: a UsageError
/// "--first-seed F with --seeds N runs past the largest seed (2^64 - 1)" where they would wrap to 0.
void require_seed_range(std::uint64_t first, int count);


/// The one rule for every file a command writes at a path the user gives (or a default one beside the
/// user's data): anv1 never replaces what is there. Refuses (UsageError, exit 2) a `path` that already
/// exists (a file, a folder, anything), that does not end in `extension` (when not empty), or whose folder
/// is missing or not writable: "--png 'x.png' already exists; anv1 never overwrites (remove it or choose
/// another --png)". Commands call it before any work, so that a refusal costs nothing.
void check_new_file(const std::filesystem::path& path, const std::string& flag, const std::string& extension = "");
/// The same rule for an output folder that a command fills with many files: `dir` must not exist yet
/// (it is created by the command) or be an empty folder, in a writable place.
void check_new_folder(const std::filesystem::path& dir, const std::string& flag);

/// The one stdout rule: a command's result is one line of JSON on stdout (a run's: summary.json's
/// content), nothing else, and nothing at all with --quiet; what a person reads (progress, the outcome
/// in words, tables) goes to stderr.
void print_result(bool quiet, const nlohmann::json& result);

/// Writes `j` (pretty, 2 spaces) to `path` atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& j);
/// Reads a JSON file of the user's: anv1::FileError when it cannot be read, UsageError (bad input) when
/// it nests deeper than anv1::kMaxJsonDepth or is not JSON, each naming the file.
nlohmann::json read_json(const std::filesystem::path& path);
/// read_json's check and parse of text already read; `what` names it ("'DIR/config.json'").
nlohmann::json parse_json_text(const std::string& text, const std::string& what);

/// Version string of this build.
std::string version();

/// Progress on stderr. On a terminal: one line redrawn in place (a bar, elapsed and left). Elsewhere (CI,
/// nohup, a log file): a plain line "label done/total  Ns  status" every few seconds and at the end,
/// While one lives, the runs on this thread say nothing on stderr: no Progress, no closing line (the
/// whole runs of a sweep under --mpi, on rank 0's run threads and on the workers: the command speaks for
/// them). Per thread; nests.
class SilentRuns {
 public:
  SilentRuns();
  ~SilentRuns();
  SilentRuns(const SilentRuns&) = delete;
  SilentRuns& operator=(const SilentRuns&) = delete;

 private:
  bool was_;
};
/// Whether this thread's runs are silenced (SilentRuns).
bool runs_silenced();

/// so that a long run shows that it is alive without flooding the log.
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
  bool terminal_;
  bool finished_ = false;
  long last_done_ = -1;         ///< the last update's values, for the final log line
  std::string last_status_;
  bool last_logged_ = true;     ///< whether the last update was printed (off a terminal)
  void log_line(double secs);
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace anv1::cli
