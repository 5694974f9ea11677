// The robot path through the real CLI: `anv1 center --robot tcp://...` against `anv1 nao sim` on
// loopback, stopped by Ctrl-C or SIGTERM, with credentials, and `nao sim`'s listen address guard.
// Every process is bounded in time and killed by the case that started it.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "cli_case.hpp"

extern char** environ;

namespace anv1::robustness {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// Polls `done` every 20 ms for up to `limit`; true once it holds.
bool within(std::chrono::milliseconds limit, const std::function<bool()>& done) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(20ms);
  }
  return done();
}

std::string text_of(const fs::path& p) { return fs::exists(p) ? read_file(p) : std::string(); }

// `anv1 <args>` in the background, stdout and stderr to files in `dir`; killed if still running
// when the case ends.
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

// `anv1 nao sim` on 127.0.0.1 (a free port), the kinematic head; url() once it listens.
class NaoSim {
 public:
  NaoSim(const fs::path& dir, std::vector<std::string> extra) : proc_(args(std::move(extra)), dir, "sim") {
    within(10s, [&] { return !url().empty(); });
  }
  std::string url() const {
    std::smatch m;
    const std::string out = proc_.out();
    return std::regex_search(out, m, std::regex("\"listening\":\"([^\"]+)\"")) ? m[1].str() : std::string();
  }
  void signal(int sig) const { proc_.signal(sig); }
  /// Stops it (Ctrl-C) and returns its closing counters line.
  std::string stop() {
    proc_.signal(SIGINT);
    EXPECT_EQ(proc_.wait(10s), 0) << proc_.err();
    return proc_.out();
  }

 private:
  static std::vector<std::string> args(std::vector<std::string> extra) {
    std::vector<std::string> a{"nao", "sim", "--listen", "tcp://127.0.0.1:0", "--backend", "kinematic"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  Background proc_;
};

// A small centering run on the robot at `url`: `pop` individuals (4: a generation takes about a
// second), 2 steps each, oracle perception (the sim's ground truth).
std::vector<std::string> center_args(const std::string& url, const fs::path& out, int pop = 4,
                                     int max_generations = 1000) {
  const std::string n = std::to_string(pop);
  return {"center", "--robot", url, "--perception", "oracle", "--pop", n, "--converge-count", n, "--episodes",
          "2", "--seed", "3", "--max-generations", std::to_string(max_generations), "--threads", "1",
          "--out", out.string()};
}

int csv_rows(const fs::path& csv) { return std::max(0, line_count(text_of(csv)) - 1); }

}  // namespace

// Item 12: Ctrl-C releases the camera, says where the run stopped and how to resume, exits 130.
TEST(RobotPath, CtrlCDuringCenterReleasesTheCameraAndSaysHowToResume) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "50"});
  ASSERT_FALSE(sim.url().empty());
  const fs::path run = s.path / "run";
  Background center(center_args(sim.url(), run), s.path, "center");
  ASSERT_TRUE(center.started());
  ASSERT_TRUE(within(60s, [&] { return csv_rows(run / "generations.csv") >= 1; })) << center.err();
  center.signal(SIGINT);
  const int code = center.wait(10s);
  const int saved = csv_rows(run / "generations.csv");
  CliResult r{code, center.out(), center.err()};
  expect_one_line_error(r, 130, "anv1: interrupted at generation " + std::to_string(saved + 1) + " (" +
                                    std::to_string(saved) + " saved); resume with: anv1 center --resume " +
                                    run.string() + "; the camera is released; HeadYaw stays stiff");
  EXPECT_TRUE(fs::exists(run / "checkpoint.bin"));
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// Item 12: SIGTERM before the first generation is saved: the camera is released too, and the folder
// is left so that the same command starts again (no config.json of a run that never ran).
TEST(RobotPath, SigtermBeforeAnyGenerationLeavesTheCommandToRunAgain) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "0.05"});  // a slow head and 200 individuals: generation 1 takes minutes
  ASSERT_FALSE(sim.url().empty());
  const fs::path run = s.path / "run";
  Background center(center_args(sim.url(), run, 200), s.path, "center");
  ASSERT_TRUE(center.started());
  // config.json is written once the robot is connected and the camera subscribed.
  ASSERT_TRUE(within(30s, [&] { return fs::exists(run / "config.json"); })) << center.err();
  center.signal(SIGTERM);
  CliResult r{center.wait(10s), center.out(), center.err()};
  expect_one_line_error(r, 130, "anv1: interrupted at generation 1, before any was saved; run the same command to "
                                "start again; the camera is released");
  EXPECT_FALSE(fs::exists(run / "config.json"));
  EXPECT_FALSE(fs::exists(run / "generations.csv"));
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// Item 12: a signal while the robot does not answer yet (the sim is stopped) ends the connect.
TEST(RobotPath, CtrlCWhileConnectingWritesNothing) {
  Scratch s;
  NaoSim sim(s.path, {});
  ASSERT_FALSE(sim.url().empty());
  sim.signal(SIGSTOP);  // accepts (the kernel does), never answers authenticate
  const fs::path run = s.path / "run";
  Background center(center_args(sim.url(), run), s.path, "center");
  ASSERT_TRUE(center.started());
  // Its handlers are in place before it connects; then give the connection time to be made.
  ASSERT_TRUE(within(30s, [&] { return center.has_socket(); }));
  std::this_thread::sleep_for(200ms);
  center.signal(SIGINT);
  CliResult r{center.wait(5s), center.out(), center.err()};
  sim.signal(SIGCONT);
  expect_one_line_error(r, 130, "anv1: interrupted while connecting to " + sim.url() + "; nothing was written");
  EXPECT_FALSE(fs::exists(run));
  sim.stop();
}

// Item 13: center reaches an authenticated robot with --user/--token, and a wrong token is one line.
TEST(RobotPath, CenterAuthenticatesWithUserAndToken) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "50", "--auth-user", "nao", "--auth-token", "s3cret"});
  ASSERT_FALSE(sim.url().empty());
  std::string args;
  for (const auto& a : center_args(sim.url(), s.path / "refused", 4, 1)) args += " '" + a + "'";
  CliResult bad = run_cli(args + " --user nao --token wrong");
  expect_one_line_error(bad, 1, "authentication refused by " + sim.url());
  EXPECT_FALSE(fs::exists(s.path / "refused"));  // nothing written before the robot accepted
  args.clear();
  for (const auto& a : center_args(sim.url(), s.path / "run", 4, 1)) args += " '" + a + "'";
  CliResult ok = run_cli(args + " --user nao --token s3cret");
  EXPECT_EQ(ok.code, 0) << ok.err;
  // The credentials are not stored with the run.
  EXPECT_EQ(text_of(s.path / "run" / "config.json").find("s3cret"), std::string::npos);
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// Item 14: a listen address other than loopback is refused without --allow-remote or credentials.
TEST(RobotPath, NaoSimRefusesToServeOtherMachinesUnasked) {
  CliResult r = run_cli("nao sim --backend kinematic --listen tcp://0.0.0.0:0 --duration 0.05");
  expect_one_line_error(r, 2,
                        "anv1: error: --listen must be a loopback address (127.0.0.1, ::1, localhost) unless remote "
                        "clients are allowed or credentials required, got 'tcp://0.0.0.0:0'");
  EXPECT_TRUE(r.out.empty()) << r.out;  // never listened
}

// Item 14: allowed (here with credentials, so the few milliseconds it listens are authenticated), it
// says so in one line.
TEST(RobotPath, NaoSimWarnsWhenOtherMachinesCanReachIt) {
  CliResult r = run_cli(
      "nao sim --backend kinematic --listen tcp://0.0.0.0:0 --duration 0.05 --auth-user nao --auth-token s3cret");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("anv1: warning: tcp://0.0.0.0:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is reachable from other machines; clients must authenticate"), std::string::npos) << r.err;
}

}  // namespace anv1::robustness
