// The robot path through the real CLI: `anv1 center --robot tcp://...` against `anv1 nao sim` on
// loopback, stopped by Ctrl-C or SIGTERM, with credentials, over TLS (tcps://, --cert/--key/--ca), and
// `nao sim`'s listen address guard.
// Every process is bounded in time and killed by the case that started it.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <functional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "background.hpp"
#include "cli_case.hpp"
#include "support/test_certificates.hpp"

namespace anv1::robustness {
namespace {

// `anv1 nao sim` on 127.0.0.1 (a free port; `listen` tcps://127.0.0.1:0 with --cert/--key in `extra`
// for TLS), the kinematic head; url() once it listens.
class NaoSim {
 public:
  NaoSim(const fs::path& dir, std::vector<std::string> extra, const std::string& listen = "tcp://127.0.0.1:0")
      : proc_(args(std::move(extra), listen), dir, "sim") {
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
  static std::vector<std::string> args(std::vector<std::string> extra, const std::string& listen) {
    std::vector<std::string> a{"nao", "sim", "--listen", listen, "--backend", "kinematic"};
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
          "2", "--seed", "3", "--generations", std::to_string(max_generations), "--threads", "1",
          "--out", out.string()};
}

int csv_rows(const fs::path& csv) { return std::max(0, line_count(text_of(csv)) - 1); }

// A center run stopped by Ctrl-C: how it ended, the generations it had saved.
struct Stopped {
  CliResult result;
  int saved = 0;
  // Its line up to the camera's words, `resume` the folder it names.
  std::string line(const fs::path& resume) const {
    return "anv1: interrupted at generation " + std::to_string(saved + 1) + " (" + std::to_string(saved) +
           " saved); resume with: anv1 center --resume " + resume.string() + "; the camera is released";
  }
};

// Ctrl-C to `proc` once `run`'s generations.csv has a row.
Stopped interrupt_after_a_generation(Background& proc, const fs::path& run) {
  EXPECT_TRUE(within(60s, [&] { return csv_rows(run / "generations.csv") >= 1; })) << proc.err();
  proc.signal(SIGINT);
  const int code = proc.wait(10s);
  return {CliResult{code, proc.out(), proc.err()}, csv_rows(run / "generations.csv")};
}

}  // namespace

// Ctrl-C releases the camera, says where the run stopped and how to resume, exits 130.
TEST(RobotPath, CtrlCDuringCenterReleasesTheCameraAndSaysHowToResume) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "50"});
  ASSERT_FALSE(sim.url().empty());
  const fs::path run = s.path / "run";
  Background center(center_args(sim.url(), run), s.path, "center");
  ASSERT_TRUE(center.started());
  const Stopped stopped = interrupt_after_a_generation(center, run);
  expect_one_line_error(stopped.result, 130, stopped.line(run) + "; HeadYaw stays stiff");
  EXPECT_TRUE(fs::exists(run / "checkpoint.bin"));
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// SIGTERM before the first generation is saved: the camera is released too, and the folder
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

// In a sweep on the robot, the line names the sweep's folder: its --resume continues every run (a
// run's own folder would resume that seed alone).
TEST(RobotPath, CtrlCDuringASweepSaysHowToResumeTheSweep) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "50"});
  ASSERT_FALSE(sim.url().empty());
  const fs::path sweep = s.path / "sweep";
  std::vector<std::string> args = center_args(sim.url(), sweep);
  const auto seed = std::find(args.begin(), args.end(), "--seed");
  args.erase(seed, seed + 2);
  for (const char* a : {"--seeds", "2", "--first-seed", "3"}) args.emplace_back(a);
  Background center(args, s.path, "center");
  ASSERT_TRUE(center.started());
  const fs::path run = sweep / "seed3";
  const Stopped stopped = interrupt_after_a_generation(center, run);
  expect_one_line_error(stopped.result, 130, stopped.line(sweep));
  // The line's command continues the sweep at the interrupted run's next generation (stopped again
  // there: the runs' ends are the sweep tests' business).
  Background resumed({"center", "--resume", sweep.string()}, s.path, "resumed");
  ASSERT_TRUE(resumed.started());
  ASSERT_TRUE(within(60s, [&] { return csv_rows(run / "generations.csv") > stopped.saved; })) << resumed.err();
  resumed.signal(SIGINT);
  EXPECT_EQ(resumed.wait(10s), 130) << resumed.err();
  EXPECT_NE(resumed.err().find("resume with: anv1 center --resume " + sweep.string() + ";"), std::string::npos)
      << resumed.err();
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// a signal while the robot does not answer yet (the sim is stopped) ends the connect.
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

// center reaches an authenticated robot with --auth-user/--auth-token (the simulator's flags), and a
// wrong token is one line; the old --user/--token still work; no file of the run holds the token.
TEST(RobotPath, CenterAuthenticatesWithTheSimulatorsCredentialFlags) {
  Scratch s;
  NaoSim sim(s.path, {"--time-scale", "50", "--auth-user", "nao", "--auth-token", "s3cret"});
  ASSERT_FALSE(sim.url().empty());
  auto args_for = [&](const fs::path& out) {
    std::string args;
    for (const auto& a : center_args(sim.url(), out, 4, 1)) args += " '" + a + "'";
    return args;
  };
  CliResult bad = run_cli(args_for(s.path / "refused") + " --auth-user nao --auth-token wrong");
  expect_one_line_error(bad, 1, "authentication refused by " + sim.url());
  EXPECT_FALSE(fs::exists(s.path / "refused"));  // nothing written before the robot accepted
  CliResult ok = run_cli(args_for(s.path / "run") + " --auth-user nao --auth-token s3cret");
  EXPECT_EQ(ok.code, 0) << ok.err;
  CliResult old = run_cli(args_for(s.path / "old") + " --user nao --token s3cret --quiet");
  EXPECT_EQ(old.code, 0) << old.err;
  for (const char* file : {"config.json", "summary.json"}) {
    EXPECT_EQ(text_of(s.path / "run" / file).find("s3cret"), std::string::npos) << file;
    EXPECT_EQ(text_of(s.path / "old" / file).find("s3cret"), std::string::npos) << file;
  }
  EXPECT_EQ(ok.out.find("s3cret"), std::string::npos);
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// center over TLS: `nao sim --listen tcps://... --cert --key`, `center --robot tcps://... --ca` verifying
// it against the test CA, converging as over tcp:// (oracle perception, 4 individuals: about a second).
TEST(RobotPath, CenterConvergesOverTlsVerifiedWithCa) {
  Scratch s;
  test::TestCertificates certs;
  NaoSim sim(s.path, {"--time-scale", "50", "--start", "left", "--cert", certs.pem("server"), "--key",
                      certs.key("server")},
             "tcps://127.0.0.1:0");
  ASSERT_EQ(sim.url().rfind("tcps://127.0.0.1:", 0), 0u) << sim.url();
  const fs::path run = s.path / "run";
  std::string args = "center --robot '" + sim.url() + "' --ca '" + certs.pem("ca") +
                     "' --start left --perception oracle --pop 4 --converge-count 2 --episodes 2 --seed 1 "
                     "--generations 60 --threads 1 --quiet --out '" + run.string() + "'";
  const CliResult r = run_cli(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(text_of(run / "summary.json").find("\"converged\": true"), std::string::npos) << text_of(run / "summary.json");
  EXPECT_EQ(text_of(run / "config.json").find(certs.pem("ca")), std::string::npos);  // --ca is not recorded
  EXPECT_NE(sim.stop().find("\"subscribers_left\":0"), std::string::npos);
}

// A robot whose certificate does not verify against --ca: one line naming OpenSSL's reason, exit 1
// (a run-time failure, like an unreachable robot), nothing written.
TEST(RobotPath, ARobotCertificateThatFailsVerificationIsOneLineAndExit1) {
  Scratch s;
  test::TestCertificates certs;
  NaoSim sim(s.path, {"--cert", certs.pem("self_signed"), "--key", certs.key("self_signed")}, "tcps://127.0.0.1:0");
  ASSERT_FALSE(sim.url().empty());
  const std::string host_port = sim.url().substr(std::string("tcps://").size());
  const CliResult r = run_cli("center --robot '" + sim.url() + "' --ca '" + certs.pem("ca") +
                              "' --perception oracle --pop 4 --converge-count 2 --out '" + (s.path / "run").string() + "'");
  expect_one_line_error(r, 1, "anv1: error: TLS: the certificate of " + host_port +
                                  " failed verification: self-signed certificate (checked against " + certs.pem("ca") +
                                  ")");
  EXPECT_FALSE(fs::exists(s.path / "run"));
  expect_one_line_error(run_cli("nao probe '" + sim.url() + "' --ca '" + certs.pem("other_ca") + "'"), 1,
                        "failed verification: self-signed certificate (checked against " + certs.pem("other_ca") + ")");
  sim.stop();
}

// --ca, --cert and --key misused: exit 2, one line, before anything connects or listens.
TEST(RobotPath, TlsFlagsMisusedAreUsageErrors) {
  Scratch s;
  test::TestCertificates certs;
  const std::string out = " --out '" + (s.path / "run").string() + "'";
  expect_one_line_error(run_cli("center --ca '" + certs.pem("ca") + "'" + out), 2,
                        "anv1: error: --ca needs a tcps:// --robot (certificates are checked over TLS only), got 'sim'");
  expect_one_line_error(run_cli("center --robot tcps://127.0.0.1:1 --ca '" + (s.path / "none.pem").string() + "'" + out), 2,
                        "anv1: error: --ca '" + (s.path / "none.pem").string() + "' is not a readable file");
  expect_one_line_error(run_cli("track --robot tcp://127.0.0.1:1 --ca '" + certs.pem("ca") + "'" + out), 2,
                        "anv1: error: --ca needs a tcps:// --robot");
  expect_one_line_error(run_cli("nao probe tcps://127.0.0.1:1 --ca '" + certs.key("ca") + "'"), 2,
                        "anv1: error: --ca must be a readable PEM file of CA certificates, got '" + certs.key("ca") +
                            "' (no certificate or crl found)");
  EXPECT_FALSE(fs::exists(s.path / "run"));
  const std::string sim = "nao sim --backend kinematic --duration 0.05 --listen ";
  expect_one_line_error(run_cli(sim + "tcps://127.0.0.1:0"), 2,
                        "anv1: error: --cert must be a PEM certificate file for a tcps:// listen address, got ''");
  expect_one_line_error(run_cli(sim + "tcp://127.0.0.1:0 --cert '" + certs.pem("server") + "' --key '" +
                                certs.key("server") + "'"),
                        2, "anv1: error: --cert must be empty for a tcp:// listen address (TLS is tcps://)");
  const CliResult missing =
      run_cli(sim + "tcps://127.0.0.1:0 --cert '" + (s.path / "none.pem").string() + "' --key '" + certs.key("server") + "'");
  expect_one_line_error(missing, 2, "anv1: error: --cert must be a readable PEM certificate file, got '" +
                                        (s.path / "none.pem").string() + "' (No such file or directory)");
  EXPECT_TRUE(missing.out.empty()) << missing.out;  // never listened
  expect_one_line_error(run_cli(sim + "tcps://127.0.0.1:0 --cert '" + certs.pem("server") + "' --key '" +
                                certs.key("other_name") + "'"),
                        2, "anv1: error: --key must be the private key of the certificate in " + certs.pem("server") +
                               ", got '" + certs.key("other_name") + "' (a different key)");
}

// a listen address other than loopback is refused without --allow-remote or credentials.
TEST(RobotPath, NaoSimRefusesToServeOtherMachinesUnasked) {
  CliResult r = run_cli("nao sim --backend kinematic --listen tcp://0.0.0.0:0 --duration 0.05");
  expect_one_line_error(r, 2,
                        "anv1: error: --listen must be a loopback address (127.0.0.1, ::1, localhost) unless remote "
                        "clients are allowed or credentials required, got 'tcp://0.0.0.0:0'");
  EXPECT_TRUE(r.out.empty()) << r.out;  // never listened
}

// allowed (here with credentials, so the few milliseconds it listens are authenticated), it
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
