// `mpirun -np N anv1 ... --mpi` against a run without MPI: generations.csv (seconds aside) and the
// champion identical at N = 1, 2, 3 (oversubscribed on this 2-core host), for flappy train, center and track;
// summary.json's per-rank counts; faults on rank 1 (an exception, SIGKILL) in bounded time.
#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "robustness/cli_case.hpp"

namespace anv1::robustness {
namespace {

using Clock = std::chrono::steady_clock;

// Generous bound on any one job here (each takes about a second); the fault cases assert a tighter one.
constexpr int kJobTimeoutSeconds = 120;

// Runs `env mpirun -np <ranks> anv1 <args>` (ranks 0: anv1 alone, no mpirun), bounded by `timeout`.
CliResult run_job(int ranks, const std::string& args, const std::string& env = "", double* seconds = nullptr) {
  const std::string launcher =
      ranks == 0 ? std::string()
                 : std::string("'") + ANV1_MPIEXEC + "' --allow-run-as-root --oversubscribe -np " +
                       std::to_string(ranks) + " ";
  const auto t0 = Clock::now();
  // run_cli prefixes the CLI; the launcher goes in front through env(1).
  const std::string cmd = "env " + env + " timeout -k 5 " + std::to_string(kJobTimeoutSeconds) + " " + launcher;
  CliResult r;
  {
    static int calls = 0;
    const fs::path dir = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "mpi_io";
    fs::create_directories(dir);
    const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
    const std::string o = (dir / ("out_" + tag)).string(), e = (dir / ("err_" + tag)).string();
    const std::string full = cmd + "'" + ANV1_CLI + "' " + args + " >'" + o + "' 2>'" + e + "' </dev/null";
    const int status = std::system(full.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_file(o);
    r.err = read_file(e);
    fs::remove(o);
    fs::remove(e);
  }
  if (seconds) *seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

// The run in `dir` is the run in `ref`, and its summary counts `ranks` ranks that each evaluated some of
// the `total` evaluations.
void expect_same_run(const fs::path& dir, const fs::path& ref, int ranks, long long total) {
  EXPECT_EQ(csv_without_seconds(dir / "generations.csv"), csv_without_seconds(ref / "generations.csv")) << dir;
  EXPECT_EQ(read_file(dir / "champion.genome"), read_file(ref / "champion.genome")) << dir;
  const nlohmann::json m = json_of(dir / "summary.json").at("mpi");
  EXPECT_EQ(m.at("ranks"), ranks);
  const auto counts = m.at("evaluations_per_rank").get<std::vector<long long>>();
  ASSERT_EQ(counts.size(), static_cast<std::size_t>(ranks)) << m.dump();
  long long sum = 0;
  for (long long c : counts) {
    EXPECT_GT(c, 0) << "a rank evaluated nothing: " << m.dump();
    sum += c;
  }
  EXPECT_EQ(sum, total) << m.dump();
}

// Flappy: population 60 (12 chunks at 3 ranks), 5 generations.
const std::string kTrain = "flappy train --pop 60 --max-frames 2000 --seed 7 --threads 1 --quiet";
constexpr int kTrainPop = 60, kTrainGenerations = 5;

}  // namespace

TEST(Mpi, FlappyTrainIsTheSameAtAnyRankCount) {
  Scratch s;
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, kTrain + " --generations 5 --out '" + ref.string() + "'").code, 0);
  for (int n : {1, 2, 3}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, kTrain + " --generations 5 --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(diagnostic_lines(r.err).empty()) << r.err;
    EXPECT_EQ(r.out, "");  // --quiet, and the other ranks say nothing
    expect_same_run(dir, ref, n, kTrainPop * kTrainGenerations);
  }
}

TEST(Mpi, FlappyTrainIsTheSameWithStaticBalanceAndThreadsPerRank) {
  Scratch s;
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, kTrain + " --generations 5 --out '" + ref.string() + "'").code, 0);
  const fs::path st = s.path / "static";
  ASSERT_EQ(run_job(3, kTrain + " --generations 5 --mpi --out '" + st.string() + "'", "ANV1_MPI_BALANCE=static").code, 0);
  expect_same_run(st, ref, 3, kTrainPop * kTrainGenerations);
  EXPECT_EQ(json_of(st / "summary.json")["mpi"]["balance"], "static");
  // Hybrid: 2 ranks x 2 threads each.
  const std::string hybrid = "flappy train --pop 60 --max-frames 2000 --seed 7 --threads 2 --quiet";
  const fs::path hy = s.path / "hybrid";
  ASSERT_EQ(run_job(2, hybrid + " --generations 5 --mpi --out '" + hy.string() + "'").code, 0);
  expect_same_run(hy, ref, 2, kTrainPop * kTrainGenerations);
}

TEST(Mpi, CenterIsTheSameAtAnyRankCount) {
  Scratch s;
  // Oracle perception: the task's reset seeds per (run seed, generation, individual) are what is tested.
  const std::string oracle = "center --perception oracle --seed 2 --generations 4 --converge-count 15 --threads 1";
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, oracle + " --out '" + ref.string() + "'").code, 0);
  for (int n : {1, 2, 3}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, oracle + " --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(line_count(r.out), 1) << r.out;  // rank 0's closing line only
    expect_same_run(dir, ref, n, 15 * 4);
  }
  // LocNet in the loop: each rank renders with its own HeadWorld and classifies with its own LocNet.
  const std::string locnet = "center --seed 3 --generations 2 --converge-count 15 --threads 1";
  const fs::path lref = s.path / "lref", l3 = s.path / "l3";
  ASSERT_EQ(run_job(0, locnet + " --out '" + lref.string() + "'").code, 0);
  ASSERT_EQ(run_job(3, locnet + " --mpi --out '" + l3.string() + "'").code, 0);
  expect_same_run(l3, lref, 3, 15 * 2);
}

TEST(Mpi, CenterWithAnv2IsTheSameAtAnyRankCount) {
  Scratch s;
  // ANv2 breeds from re-measured elites and immigrants: its numbers, too, must not depend on the ranks.
  const std::string oracle =
      "center --algo anv2 --dof 2 --start top-left --perception oracle --seed 4 --generations 5 --converge-count 15 "
      "--threads 1";
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, oracle + " --out '" + ref.string() + "'").code, 0);
  for (int n : {2, 3}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, oracle + " --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    expect_same_run(dir, ref, n, 15 * 5);
  }
}

TEST(Mpi, TrackIsTheSameAtAnyRankCount) {
  // The tracking task's episode seeds (start and object path) per (run seed, generation, individual),
  // with a control net whose memory every episode starts empty.
  Scratch s;
  const std::string oracle =
      "track --perception oracle --motion walk --seed 2 --generations 3 --converge-count 15 --check-episodes 2 "
      "--threads 1 --policy recurrent --history 1";
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, oracle + " --out '" + ref.string() + "'").code, 0);
  for (int n : {2, 3}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, oracle + " --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(line_count(r.out), 1) << r.out;  // rank 0's closing line only
    expect_same_run(dir, ref, n, 15 * 3);
    EXPECT_EQ(json_of(dir / "summary.json")["centred_fraction"], json_of(ref / "summary.json")["centred_fraction"]);
  }
}

// A fault on rank 1 in generation 2 (0-based): one line of ours, a non-zero exit, within the bound; the
// checkpoint holds generations 0 and 1 and `--resume` (without MPI) ends where an unbroken run ends.
void check_fault(const std::string& fault, const std::string& words) {
  Scratch s;
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  ASSERT_EQ(run_job(0, kTrain + " --generations 5 --out '" + ref.string() + "'").code, 0);
  double seconds = 0;
  const CliResult r = run_job(3, kTrain + " --generations 5 --mpi --out '" + dir.string() + "'",
                              "ANV1_MPI_TEST_FAULT=" + fault, &seconds);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.code, 124) << "timed out: the job hung";
  EXPECT_LT(seconds, 30.0) << "the job took too long to end";
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find(words), std::string::npos) << lines[0];
  EXPECT_EQ(line_count(read_file(dir / "generations.csv")), 1 + 2) << "generations 0 and 1 complete";
  ASSERT_TRUE(fs::exists(dir / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  const CliResult resumed = run_job(0, "flappy train --quiet --resume '" + dir.string() + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(csv_without_seconds(dir / "generations.csv"), csv_without_seconds(ref / "generations.csv"));
  EXPECT_EQ(read_file(dir / "champion.genome"), read_file(ref / "champion.genome"));
}

TEST(Mpi, AnExceptionOnRank1EndsTheJobWithOneLineAndAResumableCheckpoint) {
  check_fault("throw:rank=1:generation=2", "anv1: error: rank 1: fault injected by ANV1_MPI_TEST_FAULT in generation 2");
}

TEST(Mpi, ARankKilledMidGenerationEndsTheJobWithOneLineAndAResumableCheckpoint) {
  check_fault("kill:rank=1:generation=2", "anv1: error: the MPI job was ended from outside (a rank died");
}

TEST(Mpi, ResumeWithMpiContinuesARunStartedWithout) {
  Scratch s;
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  ASSERT_EQ(run_job(0, kTrain + " --generations 5 --out '" + ref.string() + "'").code, 0);
  ASSERT_EQ(run_job(0, kTrain + " --generations 2 --out '" + dir.string() + "'").code, 0);
  const CliResult r = run_job(2, "flappy train --quiet --generations 5 --mpi --resume '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(dir / "generations.csv"), csv_without_seconds(ref / "generations.csv"));
  EXPECT_EQ(read_file(dir / "champion.genome"), read_file(ref / "champion.genome"));
}

TEST(Mpi, CompareIsTheSameOnThreeRanks) {
  Scratch s;
  const std::string cmp = "flappy compare --seeds 2 --generations 3 --pop 12 --max-frames 1000 --threads 1";
  const fs::path ref = s.path / "ref", dir = s.path / "np3";
  ASSERT_EQ(run_job(0, cmp + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(3, cmp + " --mpi --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  for (const char* f : {"anv1_seed1.csv", "anv1_seed2.csv", "batchu_seed1.csv", "batchu_seed2.csv"})
    EXPECT_EQ(csv_without_seconds(dir / f), csv_without_seconds(ref / f)) << f;
  EXPECT_EQ(json_of(dir / "summary.json").at("per_seed"), json_of(ref / "summary.json").at("per_seed"));
  const auto counts = json_of(dir / "summary.json")["mpi"]["evaluations_per_rank"].get<std::vector<long long>>();
  ASSERT_EQ(counts.size(), 3u);
  long long sum = 0;
  for (long long c : counts) {
    EXPECT_GT(c, 0);
    sum += c;
  }
  EXPECT_EQ(sum, 2 * 2 * 3 * 12);
}

TEST(Mpi, ARefusedOptionEndsEveryRankWithOneLine) {
  Scratch s;
  const CliResult r = run_job(2, "flappy train --pop 1 --mpi --out '" + (s.path / "run").string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("--pop must be in 2..1000000, got 1"), std::string::npos);
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

TEST(Mpi, MpirunWithoutTheFlagIsRefusedBeforeAnyWrite) {
  Scratch s;
  const CliResult r = run_job(2, "flappy train --pop 6 --generations 2 --out '" + (s.path / "run").string() + "'");
  EXPECT_EQ(r.code, 2) << r.err;
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;  // rank 0's line only
  EXPECT_NE(lines[0].find("started by mpirun with 2 ranks but without --mpi"), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

}  // namespace anv1::robustness
