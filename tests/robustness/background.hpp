#pragma once
// A CLI process in the background, for the cases that stop one (Ctrl-C, SIGTERM, SIGKILL) while it
// works: started with posix_spawn, stdin from /dev/null, stdout and stderr to files, killed if still
// running when the case ends.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "cli_case.hpp"

extern char** environ;

namespace anv1::robustness {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Polls `done` every 20 ms for up to `limit`; true once it holds.
inline bool within(std::chrono::milliseconds limit, const std::function<bool()>& done) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return done();
}

inline std::string text_of(const fs::path& p) { return fs::exists(p) ? read_file(p) : std::string(); }

/// `anv1 <args>` in the background, stdout and stderr to files in `dir`; killed if still running
/// when the case ends.
class Background {
 public:
  Background(const std::vector<std::string>& args, const fs::path& dir, const std::string& name)
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")) {
    std::vector<std::string> argv{ANV1_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, ANV1_CLI, &fa, nullptr, cargv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
  }
  ~Background() {
    if (pid_ > 0 && code_ < 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;

  bool started() const { return pid_ > 0; }
  /// True once it holds a socket (a connection under way).
  bool has_socket() const {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid_) + "/fd", ec)) {
      const fs::path target = fs::read_symlink(e.path(), ec);
      if (!ec && target.string().rfind("socket:", 0) == 0) return true;
    }
    return false;
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// The exit code (128 + N when killed by signal N), or -1 when it has not ended within `limit`.
  int wait(std::chrono::milliseconds limit) {
    within(limit, [&] {
      int status = 0;
      if (code_ < 0 && ::waitpid(pid_, &status, WNOHANG) == pid_)
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return code_ >= 0;
    });
    return code_;
  }
  std::string out() const { return text_of(out_); }
  std::string err() const { return text_of(err_); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  int code_ = -1;
};

}  // namespace anv1::robustness
