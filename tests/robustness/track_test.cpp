// `anv1 track`: bad flags are refused in one line before anything is written; a run killed mid-way
// resumes from its checkpoint to the uninterrupted run's numbers; --resume refuses another motion.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

const std::string kSmall = "track --perception oracle --pop 6 --converge-count 6 --check-episodes 2 --trials 1 --threads 1 ";

std::string out_flag(const fs::path& dir) { return " --out '" + dir.string() + "'"; }

int csv_rows(const fs::path& p) { return fs::exists(p) ? line_count(read_file(p)) - 1 : 0; }

}  // namespace

TEST(Track, BadMotionIsRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli("track --motion zigzag" + out_flag(dir)), 2,
                        "--motion must be one of sine, walk, sweep, got 'zigzag'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Track, SpeedOutOfRangeIsRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli("track --speed 5" + out_flag(dir)), 2, "--speed must be in [0, 4], got 5");
  expect_one_line_error(run_cli("track --speed -0.5" + out_flag(dir)), 2, "--speed must be in [0, 4], got -0.5");
  expect_one_line_error(run_cli("track --speed fast" + out_flag(dir)), 2, "--speed");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Track, MissingOutIsRefused) {
  expect_one_line_error(run_cli("track --perception oracle"), 2, "--out DIR is required");
}

TEST(Track, OtherBadFlagsNameTheFlag) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli("track --steps 0" + out_flag(dir)), 2, "--steps must be in 1..1000, got 0");
  expect_one_line_error(run_cli("track --trials 101" + out_flag(dir)), 2, "--trials must be in 1..100, got 101");
  expect_one_line_error(run_cli("track --increment 50" + out_flag(dir)), 2, "--increment must be in (0, 45] degrees, got 50");
  expect_one_line_error(run_cli("track --generations 0" + out_flag(dir)), 2, "--generations must be >= 1, got 0");
  expect_one_line_error(run_cli("track --check-episodes 0" + out_flag(dir)), 2, "--check-episodes must be in 1..10000, got 0");
  expect_one_line_error(run_cli("track --robot udp://nao" + out_flag(dir)), 2,
                        "--robot must be sim, tcp://host:port or tcps://host:port, got 'udp://nao'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Track, HelpGivesTheSpeedRange) {
  const CliResult r = run_cli("track --help");
  ASSERT_EQ(r.code, 0);
  const auto at = r.out.find("--speed");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("must be in [0, 4]", at), std::string::npos) << r.out;
}

TEST(Track, AKilledRunResumesToTheUninterruptedRunsNumbers) {
  Scratch s;
  const fs::path whole = s.path / "whole", part = s.path / "part";
  // 200 steps an episode: long enough generations (about 0.5 s) to kill the run between two.
  const std::string run = kSmall + "--motion walk --speed 0.5 --steps 200 --seed 3 --generations 8";
  ASSERT_EQ(run_cli(run + out_flag(whole)).code, 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string cmd = std::string("exec '") + ANV1_CLI + "' " + run + out_flag(part) + " >/dev/null 2>&1";
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (csv_rows(part / "generations.csv") < 2 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (fs::exists(part / "summary.json")) GTEST_SKIP() << "the run finished before it could be killed";
  ASSERT_GE(csv_rows(part / "generations.csv"), 2);
  expect_one_line_error(run_cli("track --resume '" + part.string() + "' --motion sine"), 2,
                        "--motion sine conflicts with the run");
  const CliResult r = run_cli("track --resume '" + part.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(whole / "generations.csv"), csv_without_seconds(part / "generations.csv"));
  EXPECT_EQ(read_file(whole / "champion.genome"), read_file(part / "champion.genome"));
  EXPECT_EQ(json_of(whole / "summary.json")["centred_fraction"], json_of(part / "summary.json")["centred_fraction"]);
  EXPECT_EQ(json_of(part / "config.json")["motion"], "walk");
}

TEST(Track, SummaryComparesTheChampionWithTheRuleAndChance) {
  Scratch s;
  const fs::path dir = s.path / "run";
  const CliResult r = run_cli(kSmall + "--motion sweep --speed 0.5 --generations 2" + out_flag(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = json_of(dir / "summary.json");
  for (const double f : {j["centred_fraction"].get<double>(), j["reference_centred_fraction"]["rule"].get<double>(),
                         j["reference_centred_fraction"]["random"].get<double>()}) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  // Sweeping 5 deg a step against 10 deg moves, the rule is centred exactly every other step.
  EXPECT_DOUBLE_EQ(j["reference_centred_fraction"]["rule"].get<double>(), 0.5);
  EXPECT_TRUE(fs::exists(dir / "learning_curve.png"));
  EXPECT_NE(read_file(dir / "generations.csv").find("at_goal"), std::string::npos);
}

}  // namespace anv1::robustness
