#include "cli.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <thread>

#include "anv1/core/files.hpp"
#include "anv1/core/thread_pool.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/nao/transport.hpp"
#include "anv1/version.hpp"

namespace anv1::cli {

void naming_flags(const FlagNames& flags, const std::function<void()>& command) {
  try {
    command();
  } catch (const ConfigError& e) {
    const auto flag = flags.find(e.field());
    if (flag == flags.end()) throw;
    throw ConfigError(flag->second, e.requirement(), e.got());
  }
}

std::string requirement_of(const FlagNames& flags, const std::string& flag, const std::function<void()>& refuse) {
  try {
    naming_flags(flags, refuse);
  } catch (const ConfigError& e) {
    if (e.field() == flag) return e.requirement();
  } catch (...) {
    // Not a range check: the help says nothing about it.
  }
  return "";
}

std::string with_requirement(const std::string& help, const std::string& requirement) {
  return requirement.empty() ? help : help + "; must be " + requirement;
}

CLI::Option* add_u64_option(CLI::App& app, const std::string& flag, std::uint64_t& value, const std::string& help) {
  // CLI11 reads "-5" as 2^64-5 and clamps 2^64 and above to 2^64-1: two runs the user told apart would
  // be the same run. So the text is checked before CLI11 converts it.
  CLI::Validator whole(
      [flag](std::string& input) {
        if (!input.empty() && input.find_first_not_of("0123456789") == std::string::npos) {
          errno = 0;
          (void)std::strtoull(input.c_str(), nullptr, 10);
          if (errno != ERANGE) return std::string();
        }
        throw ConfigError(flag, "a whole number in 0.." + std::to_string(std::numeric_limits<std::uint64_t>::max()),
                          "'" + input + "'");
      },
      "");
  return app.add_option(flag, value, help)->type_name("UINT")->transform(whole)->capture_default_str();
}

namespace {

std::string command_path(const CLI::App* app) {
  std::string s = app->get_name();
  for (const CLI::App* p = app->get_parent(); p != nullptr; p = p->get_parent()) s = p->get_name() + " " + s;
  return s;
}

std::string command_names(const CLI::App& app) {
  std::string s;
  for (const CLI::App* sub : app.get_subcommands({})) s += (s.empty() ? "" : ", ") + sub->get_name();
  return s;
}

// "; must be <R>" at the end of an option's help (with_requirement), or "".
std::string stated_requirement(const std::string& help) {
  const std::size_t at = help.rfind("; must be ");
  return at == std::string::npos ? "" : help.substr(at + 10);
}

}  // namespace

std::string parse_error_message(const CLI::App& root, const CLI::ParseError& e, const std::vector<std::string>& args) {
  // The command the words name, as far as they name one; only command groups (anv1, flappy, locnet, nao)
  // have subcommands, and they take no option with a value, so every other word names a command.
  const CLI::App* at = &root;
  for (const std::string& a : args) {
    if (at->get_subcommands({}).empty()) break;
    if (a.empty()) continue;
    if (a[0] == '-') {
      const std::string name = a.substr(0, a.find('='));
      if (at->get_option_no_throw(name) == nullptr)
        return "unknown option '" + name + "' for '" + command_path(at) + "' (see '" + command_path(at) + " --help')";
      continue;
    }
    const CLI::App* next = nullptr;
    for (const CLI::App* sub : at->get_subcommands({}))
      if (sub->get_name() == a) next = sub;
    if (next == nullptr)
      return "unknown command '" + a + "' for '" + command_path(at) + "'; commands: " + command_names(*at);
    at = next;
  }
  const std::string what = e.what();
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && !at->get_subcommands({}).empty())
    return "'" + command_path(at) + "' needs a command: " + command_names(*at) + " (see '" + command_path(at) +
           " --help')";
  const std::string conv = "Could not convert: ";
  const std::size_t eq = what.find(" = ");
  if (dynamic_cast<const CLI::ConversionError*>(&e) != nullptr && what.rfind(conv, 0) == 0 && eq != std::string::npos) {
    const std::string flag = what.substr(conv.size(), eq - conv.size()), value = what.substr(eq + 3);
    const CLI::Option* opt = at->get_option_no_throw(flag);
    const std::string type = opt != nullptr ? opt->get_type_name() : "";
    std::string requirement = type == "FLOAT" ? "a number" : type == "UINT" ? "a whole number" : "an integer";
    // The range the help states, so that the user reads the same words as for a number out of range.
    std::string range = opt != nullptr ? stated_requirement(opt->get_description()) : "";
    if (range.rfind("finite and ", 0) == 0) range = range.substr(11);
    if (!range.empty()) requirement += " " + range;
    else if (value.find_first_not_of("-0123456789") == std::string::npos) requirement += " of a size it can hold";
    return flag + " must be " + requirement + ", got '" + value + "'";
  }
  // A flag given twice: CLI11 says "--seed: At Most 1 required but received 2".
  const std::string at_most = ": At Most 1 required but received ";
  const std::size_t am = what.find(at_most);
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&e) != nullptr && am != std::string::npos)
    return what.substr(0, am) + " is given " + what.substr(am + at_most.size()) + " times; give it once";
  return what + " (see '" + command_path(at) + " --help')";
}

CLI::Option* add_threads(CLI::App& app, int& threads, const std::string& requirement) {
  const std::string cap = !requirement.empty() ? requirement : requirement_of({{"ThreadPool.threads", "--threads"}}, "--threads", [] {
    ThreadPool refused(std::numeric_limits<int>::max());
  });
  return app.add_option("--threads", threads,
                        with_requirement("Worker threads (0 = all cores); results do not depend on it", cap.empty() ? "" : "0 or " + cap))
      ->capture_default_str();
}

std::set<std::string> given_flags(const CLI::App& app) {
  std::set<std::string> given;
  // By the long name: get_name() is empty for a hidden option (an old name kept as an alias).
  for (const CLI::Option* opt : app.get_options())
    if (opt->count() > 0) given.insert(opt->get_lnames().empty() ? opt->get_name() : "--" + opt->get_lnames().front());
  return given;
}


int resolve_threads(int threads) {
  require_at_least("--threads", threads, 0);
  if (threads > 0) return threads;
  unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

void require_seed_range(std::uint64_t first, int count) {
  // In integers: a double rounds 2^64 - 1 + 1 back to 2^64 - 1 and lets the wrap through.
  if (count >= 1 && static_cast<std::uint64_t>(count - 1) > std::numeric_limits<std::uint64_t>::max() - first)
    throw UsageError("--first-seed " + std::to_string(first) + " with --seeds " + std::to_string(count) +
                     " runs past the largest seed (2^64 - 1)");
}

void check_robot_url(const std::string& flag, const std::string& url) {
  try {
    (void)nao::parse_url(url);
  } catch (const std::invalid_argument& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

void check_ca_file(const std::string& file, const std::string& url, const std::string& url_flag) {
  if (url.rfind("tcps://", 0) != 0)
    throw UsageError("--ca needs a tcps:// " + url_flag + " (certificates are checked over TLS only), got '" + url + "'");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec) || ::access(file.c_str(), R_OK) != 0)
    throw UsageError("--ca '" + file + "' is not a readable file");
}

namespace {

[[noreturn]] void refuse_existing(const std::filesystem::path& path, const std::string& flag) {
  throw UsageError(flag + " '" + path.string() + "' already exists; anv1 never overwrites (remove it or choose another " +
                   flag + ")");
}

// `dir` (where a new entry goes) must be an existing, writable folder.
void require_writable_folder(const std::filesystem::path& dir, const std::string& flag, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw UsageError(flag + " '" + path.string() + "': folder '" + dir.string() + "' does not exist");
  // access() also reports a read-only file system, for root too.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError(flag + " '" + path.string() + "': folder '" + dir.string() + "' is not writable");
}

std::filesystem::path folder_of(const std::filesystem::path& path) {
  return path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
}

}  // namespace

void check_new_file(const std::filesystem::path& path, const std::string& flag, const std::string& extension) {
  namespace fs = std::filesystem;
  std::error_code ec;
  // symlink_status: a dangling link is there too, and writing would follow it.
  if (fs::exists(fs::symlink_status(path, ec))) refuse_existing(path, flag);
  if (!extension.empty() && path.extension() != extension)
    throw UsageError(flag + " must name a " + extension + " file, got '" + path.string() + "'");
  require_writable_folder(folder_of(path), flag, path);
}

void check_new_folder(const std::filesystem::path& dir, const std::string& flag) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) {
    // Created later with its missing parents: the nearest existing one must take a new entry.
    fs::path up = dir.parent_path();
    while (!up.empty() && !fs::exists(up, ec) && up != up.parent_path()) up = up.parent_path();
    require_writable_folder(up.empty() ? fs::path(".") : up, flag, dir);
    return;
  }
  if (!fs::is_directory(st)) throw UsageError(flag + " '" + dir.string() + "' is a file, not a folder");
  if (!fs::is_empty(dir, ec)) refuse_existing(dir, flag);
  require_writable_folder(dir, flag, dir);
}

void print_result(bool quiet, const nlohmann::json& result) {
  if (quiet) return;
  std::printf("%s\n", result.dump().c_str());
  std::fflush(stdout);
}

std::string version() { return ANV1_VERSION_STRING; }

// Off a terminal, at most one line per this many seconds (and the last one).
constexpr std::chrono::seconds kLogEvery{5};

namespace {
thread_local bool t_runs_silenced = false;
}  // namespace

SilentRuns::SilentRuns() : was_(t_runs_silenced) { t_runs_silenced = true; }
SilentRuns::~SilentRuns() { t_runs_silenced = was_; }
bool runs_silenced() { return t_runs_silenced; }

Progress::Progress(std::string label, long total)
    : label_(std::move(label)), total_(total), terminal_(isatty(STDERR_FILENO) == 1),
      finished_(t_runs_silenced), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { finish(); }

void Progress::log_line(double secs) {
  std::fprintf(stderr, "%s %ld/%ld  %.0fs%s%s\n", label_.c_str(), last_done_, total_, secs, last_status_.empty() ? "" : "  ",
               last_status_.c_str());
  std::fflush(stderr);
  last_logged_ = true;
}

void Progress::update(long done, const std::string& status) {
  if (finished_) return;
  auto now = std::chrono::steady_clock::now();
  double secs = std::chrono::duration<double>(now - start_).count();
  if (!terminal_) {
    last_done_ = done;
    last_status_ = status;
    last_logged_ = false;
    if (done >= total_ || last_draw_ == std::chrono::steady_clock::time_point{} || now - last_draw_ >= kLogEvery) {
      // The first line at once, so that a log shows the run started.
      last_draw_ = now;
      log_line(secs);
    }
    return;
  }
  // Redraw at most 10 times a second so that the display costs nothing measurable.
  if (done < total_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  constexpr int kWidth = 30;
  int filled = total_ > 0 ? static_cast<int>(kWidth * done / total_) : 0;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  double eta = done > 0 && total_ > done ? secs / done * (total_ - done) : 0.0;
  std::fprintf(stderr, "\r\033[K%s [%s] %ld/%ld  %.0fs elapsed, ~%.0fs left  %s", label_.c_str(), bar.c_str(),
               done, total_, secs, eta, status.c_str());
  std::fflush(stderr);
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (!terminal_) {
    // A run that stopped early (converged) logs where it stopped.
    if (!last_logged_) log_line(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    return;
  }
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace anv1::cli
