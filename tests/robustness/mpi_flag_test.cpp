// --mpi through the real CLI without mpirun (one rank): the same numbers as without it, on every
// command that takes it; its refusals (a robot, a build without MPI). Runs on several ranks, faults
// and the per-rank counts are tests/mpi (label mpi).
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

// Why a case that starts MPI does not run here, or "" when it does. Open MPI's own allocations would
// be reported by LeakSanitizer: MPI runs are left to the Release pass (tools/test.sh, README).
std::string why_no_mpi_run() {
#if defined(__SANITIZE_ADDRESS__)
  return "starts MPI; MPI runs are left to the Release pass (Open MPI's allocations under LeakSanitizer)";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return "starts MPI; MPI runs are left to the Release pass (Open MPI's allocations under LeakSanitizer)";
#endif
#endif
#ifndef ANV1_CLI_HAS_MPI
  return "this anv1 is built without MPI (see RefusedByABuildWithoutMpi)";
#endif
  return "";
}

std::string train(const fs::path& dir, const std::string& extra) {
  return "flappy train --pop 12 --generations 3 --max-frames 300 --seed 4 --threads 1 --quiet --out '" +
         dir.string() + "' " + extra;
}

}  // namespace

TEST(MpiFlag, TrainOutsideMpirunGivesTheSameNumbers) {
  if (const std::string why = why_no_mpi_run(); !why.empty()) GTEST_SKIP() << why;
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "plain", "")).code, 0);
  const CliResult r = run_cli(train(s.path / "mpi", "--mpi"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(diagnostic_lines(r.err).empty()) << r.err;
  EXPECT_EQ(csv_without_seconds(s.path / "mpi" / "generations.csv"),
            csv_without_seconds(s.path / "plain" / "generations.csv"));
  EXPECT_EQ(read_file(s.path / "mpi" / "champion.genome"), read_file(s.path / "plain" / "champion.genome"));
  EXPECT_EQ(read_file(s.path / "mpi" / "config.json"), read_file(s.path / "plain" / "config.json"));
  const nlohmann::json m = json_of(s.path / "mpi" / "summary.json").at("mpi");
  EXPECT_EQ(m.at("ranks"), 1);
  EXPECT_EQ(m.at("evaluations_per_rank"), nlohmann::json::array({12 * 3}));
  EXPECT_TRUE(json_of(s.path / "plain" / "summary.json").at("mpi").is_null());
}

TEST(MpiFlag, ResumeContinuesAnMpiRunWithoutMpiAndAnotherWithIt) {
  if (const std::string why = why_no_mpi_run(); !why.empty()) GTEST_SKIP() << why;
  Scratch s;
  const std::string run = "flappy train --pop 12 --max-frames 300 --seed 4 --threads 1 --quiet";
  ASSERT_EQ(run_cli(run + " --generations 4 --out '" + (s.path / "plain").string() + "'").code, 0);
  ASSERT_EQ(run_cli(run + " --generations 2 --mpi --out '" + (s.path / "a").string() + "'").code, 0);
  ASSERT_EQ(run_cli(run + " --generations 2 --out '" + (s.path / "b").string() + "'").code, 0);
  const CliResult ra = run_cli("flappy train --quiet --generations 4 --resume '" + (s.path / "a").string() + "'");
  const CliResult rb = run_cli("flappy train --quiet --generations 4 --mpi --resume '" + (s.path / "b").string() + "'");
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(rb.code, 0) << rb.err;
  for (const char* d : {"a", "b"}) {
    EXPECT_EQ(csv_without_seconds(s.path / d / "generations.csv"),
              csv_without_seconds(s.path / "plain" / "generations.csv")) << d;
    EXPECT_EQ(read_file(s.path / d / "champion.genome"), read_file(s.path / "plain" / "champion.genome")) << d;
  }
}

TEST(MpiFlag, CenterOutsideMpirunGivesTheSameNumbers) {
  if (const std::string why = why_no_mpi_run(); !why.empty()) GTEST_SKIP() << why;
  Scratch s;
  const std::string run = "center --perception oracle --seed 2 --generations 3 --converge-count 15 --threads 1";
  ASSERT_EQ(run_cli(run + " --out '" + (s.path / "plain").string() + "'").code, 0);
  const CliResult r = run_cli(run + " --mpi --out '" + (s.path / "mpi").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(s.path / "mpi" / "generations.csv"),
            csv_without_seconds(s.path / "plain" / "generations.csv"));
  EXPECT_EQ(read_file(s.path / "mpi" / "champion.genome"), read_file(s.path / "plain" / "champion.genome"));
  EXPECT_EQ(json_of(s.path / "mpi" / "summary.json").at("mpi").at("evaluations_per_rank"),
            nlohmann::json::array({15 * 3}));
}

TEST(MpiFlag, CompareAndReproduceOutsideMpirunGiveTheSameNumbers) {
  if (const std::string why = why_no_mpi_run(); !why.empty()) GTEST_SKIP() << why;
  Scratch s;
  const std::string cmp = "flappy compare --seeds 2 --generations 2 --pop 6 --max-frames 300 --threads 2";
  ASSERT_EQ(run_cli(cmp + " --out '" + (s.path / "plain").string() + "'").code, 0);
  const CliResult r = run_cli(cmp + " --mpi --out '" + (s.path / "mpi").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"anv1_seed1.csv", "batchu_seed2.csv"})
    EXPECT_EQ(csv_without_seconds(s.path / "mpi" / f), csv_without_seconds(s.path / "plain" / f)) << f;
  const nlohmann::json a = json_of(s.path / "plain" / "summary.json"), b = json_of(s.path / "mpi" / "summary.json");
  EXPECT_EQ(a.at("per_seed"), b.at("per_seed"));
  // 2 seeds x 2 algorithms: at least as many runs as the one rank, so whole runs, all on rank 0.
  EXPECT_EQ(b.at("mpi").at("mode"), "runs");
  EXPECT_EQ(b.at("mpi").at("runs_per_rank"), nlohmann::json::array({2 * 2}));

  const std::string rep = "reproduce --skip-flappy --center-seeds 1 --perception oracle --threads 1";
  ASSERT_EQ(run_cli(rep + " --out '" + (s.path / "rplain").string() + "'").code, 0);
  const CliResult rr = run_cli(rep + " --mpi --out '" + (s.path / "rmpi").string() + "'");
  ASSERT_EQ(rr.code, 0) << rr.err;
  const nlohmann::json ca = json_of(s.path / "rplain" / "summary.json").at("center");
  const nlohmann::json cb = json_of(s.path / "rmpi" / "summary.json").at("center");
  EXPECT_EQ(ca.at("converged"), cb.at("converged"));
  ASSERT_EQ(ca.at("experiments").size(), cb.at("experiments").size());
  for (std::size_t i = 0; i < ca.at("experiments").size(); ++i)
    EXPECT_EQ(ca["experiments"][i]["generations"], cb["experiments"][i]["generations"]) << i;
  EXPECT_EQ(csv_without_seconds(s.path / "rmpi" / "center" / "left_seed1" / "generations.csv"),
            csv_without_seconds(s.path / "rplain" / "center" / "left_seed1" / "generations.csv"));
}

TEST(MpiFlag, RefusedWithARobot) {
  Scratch s;
  const fs::path out = s.path / "run";
  const CliResult r = run_cli("center --robot tcp://127.0.0.1:9 --mpi --out '" + out.string() + "'");
  expect_one_line_error(r, 2, "--mpi with --robot tcp://127.0.0.1:9: one robot cannot be shared by ranks");
  EXPECT_FALSE(fs::exists(out));
}

TEST(MpiFlag, RefusedByABuildWithoutMpi) {
#ifdef ANV1_CLI_HAS_MPI
  GTEST_SKIP() << "this anv1 is built with MPI (see the other MpiFlag cases)";
#endif
  Scratch s;
  for (const std::string cmd : {"flappy train", "flappy compare", "center", "reproduce"}) {
    const fs::path out = s.path / "run";
    const CliResult r = run_cli(cmd + " --mpi --out '" + out.string() + "'");
    expect_one_line_error(r, 2, "--mpi: this anv1 was built without MPI");
    EXPECT_FALSE(fs::exists(out)) << cmd;
  }
}

}  // namespace anv1::robustness
