// `mpirun -np N anv1 ... --mpi` against a run without MPI: generations.csv (seconds aside) and the
// champion identical at N = 1, 2, 3 (oversubscribed on this 2-core host), for flappy train, center and track;
// whole runs on the ranks for flappy compare, center and track sweeps, lifelong and reproduce; summary.json's
// per-rank counts; faults on rank 1 (an exception, SIGKILL), mid-generation or mid-sweep, in bounded time.
#include <chrono>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "anv1/core/files.hpp"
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

// The runs of a comparison in `dir` are those in `ref`: every per-run CSV (seconds aside) and the summary's
// per-seed results.
void expect_same_compare(const fs::path& dir, const fs::path& ref, int seeds) {
  for (int k = 1; k <= seeds; ++k)
    for (const char* algo : {"anv1", "batchu"}) {
      const std::string f = std::string(algo) + "_seed" + std::to_string(k) + ".csv";
      EXPECT_EQ(csv_without_seconds(dir / f), csv_without_seconds(ref / f)) << dir / f;
    }
  EXPECT_EQ(json_of(dir / "summary.json").at("per_seed"), json_of(ref / "summary.json").at("per_seed"));
  EXPECT_EQ(json_of(dir / "summary.json").at("learning"), json_of(ref / "summary.json").at("learning"));
}

// summary.json's "mpi" of whole runs: `ranks` ranks that ran `runs` runs between them, each run once, and
// every rank some (rank 0 hands the first runs to the workers once they have all answered).
void expect_whole_runs(const nlohmann::json& m, int ranks, int runs) {
  EXPECT_EQ(m.at("mode"), "runs") << m.dump();
  EXPECT_EQ(m.at("ranks"), ranks);
  const auto per_rank = m.at("runs_per_rank").get<std::vector<int>>();
  ASSERT_EQ(per_rank.size(), static_cast<std::size_t>(ranks)) << m.dump();
  int sum = 0;
  for (int c : per_rank) {
    EXPECT_GT(c, 0) << "a rank ran nothing: " << m.dump();
    sum += c;
  }
  EXPECT_EQ(sum, runs) << m.dump();
  const auto rank_of = m.at("rank_of_run").get<std::vector<int>>();
  ASSERT_EQ(rank_of.size(), static_cast<std::size_t>(runs));
  for (int r : rank_of) EXPECT_TRUE(r >= 0 && r < ranks) << m.dump();
}

// Runs long enough (about 0.1 s each) that every rank takes some.
const std::string kCompare = "flappy compare --generations 4 --pop 30 --max-frames 3000 --threads 1 --quiet";

TEST(Mpi, CompareHandsWholeRunsToTheRanksWithTheSameNumbers) {
  Scratch s;
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, kCompare + " --seeds 3 --out '" + ref.string() + "'").code, 0);
  for (int n : {2, 3}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, kCompare + " --seeds 3 --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(diagnostic_lines(r.err).empty()) << r.err;
    EXPECT_EQ(r.out, "");
    expect_same_compare(dir, ref, 3);
    expect_whole_runs(json_of(dir / "summary.json").at("mpi"), n, 6);
  }
}

TEST(Mpi, CompareWithFewerRunsThanRanksSpreadsEachGeneration) {
  Scratch s;
  const std::string cmp = "flappy compare --seeds 1 --generations 3 --pop 12 --max-frames 1000 --threads 1 --quiet";
  const fs::path ref = s.path / "ref", dir = s.path / "np3";
  ASSERT_EQ(run_job(0, cmp + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(3, cmp + " --mpi --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_compare(dir, ref, 1);
  const nlohmann::json m = json_of(dir / "summary.json")["mpi"];
  EXPECT_EQ(m.at("mode"), "generations");
  const auto counts = m.at("evaluations_per_rank").get<std::vector<long long>>();
  ASSERT_EQ(counts.size(), 3u);
  long long sum = 0;
  for (long long c : counts) {
    EXPECT_GT(c, 0);
    sum += c;
  }
  EXPECT_EQ(sum, 1 * 2 * 3 * 12);
}

TEST(Mpi, ACenterSweepIsItsSingleRunsAtAnyRankCount) {
  Scratch s;
  const std::string run = "center --perception oracle --generations 3 --converge-count 15 --threads 1 --quiet";
  // The sweep's run of seed 5 is `center --seed 5`.
  const fs::path single = s.path / "single";
  ASSERT_EQ(run_job(0, run + " --seed 5 --out '" + single.string() + "'").code, 0);
  const fs::path ref = s.path / "ref";
  ASSERT_EQ(run_job(0, run + " --seeds 3 --first-seed 4 --out '" + ref.string() + "'").code, 0);
  EXPECT_EQ(csv_without_seconds(ref / "seed5" / "generations.csv"), csv_without_seconds(single / "generations.csv"));
  EXPECT_EQ(read_file(ref / "seed5" / "champion.genome"), read_file(single / "champion.genome"));
  // 3 runs: whole runs on 2 and 3 ranks; on 4 ranks each run's generations are spread.
  for (int n : {2, 3, 4}) {
    const fs::path dir = s.path / ("np" + std::to_string(n));
    const CliResult r = run_job(n, run + " --seeds 3 --first-seed 4 --mpi --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* seed : {"seed4", "seed5", "seed6"}) {
      EXPECT_EQ(csv_without_seconds(dir / seed / "generations.csv"), csv_without_seconds(ref / seed / "generations.csv"))
          << n << " " << seed;
      EXPECT_EQ(read_file(dir / seed / "champion.genome"), read_file(ref / seed / "champion.genome")) << n << seed;
    }
    EXPECT_EQ(read_file(dir / "sweep.csv"), read_file(ref / "sweep.csv"));
    const nlohmann::json sum = json_of(dir / "summary.json");
    EXPECT_EQ(sum.at("runs"), json_of(ref / "summary.json").at("runs"));
    if (n < 4) expect_whole_runs(sum.at("mpi"), n, 3);
    else EXPECT_EQ(sum.at("mpi").at("mode"), "generations") << sum.at("mpi").dump();
  }
}

TEST(Mpi, ACenterSweepResumedOnTheRanksRaisesTheGenerationLimitOfEveryRun) {
  Scratch s;
  const std::string run = "center --perception oracle --converge-count 15 --threads 1 --quiet --seeds 3";
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  ASSERT_EQ(run_job(0, run + " --generations 4 --out '" + ref.string() + "'").code, 0);
  ASSERT_EQ(run_job(2, run + " --generations 2 --mpi --out '" + dir.string() + "'").code, 0);
  fs::remove_all(dir / "seed3");  // never started
  const CliResult r = run_job(2, "center --quiet --generations 4 --mpi --resume '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* seed : {"seed1", "seed2", "seed3"})
    EXPECT_EQ(csv_without_seconds(dir / seed / "generations.csv"), csv_without_seconds(ref / seed / "generations.csv"))
        << seed;
  EXPECT_EQ(json_of(dir / "summary.json").at("runs"), json_of(ref / "summary.json").at("runs"));
  expect_whole_runs(json_of(dir / "summary.json").at("mpi"), 2, 3);
  // A limit below what the runs have done is refused as bad usage, whichever rank meets it, in one line
  // that names the sweep's own folder.
  const CliResult low = run_job(2, "center --quiet --generations 2 --mpi --resume '" + dir.string() + "'");
  EXPECT_EQ(low.code, 2) << low.err;
  const std::vector<std::string> lines = diagnostic_lines(low.err);
  ASSERT_EQ(lines.size(), 1u) << low.err;
  EXPECT_NE(lines[0].find("--generations 2"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("anv1-run-"), std::string::npos) << "names a worker's scratch folder: " << lines[0];
}

TEST(Mpi, ATrackSweepIsTheSameOnTwoRanks) {
  Scratch s;
  const std::string run =
      "track --perception oracle --motion walk --seeds 2 --generations 2 --converge-count 15 --check-episodes 2 "
      "--threads 1 --quiet";
  const fs::path ref = s.path / "ref", dir = s.path / "np2";
  ASSERT_EQ(run_job(0, run + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(2, run + " --mpi --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* seed : {"seed1", "seed2"})
    EXPECT_EQ(csv_without_seconds(dir / seed / "generations.csv"), csv_without_seconds(ref / seed / "generations.csv"));
  EXPECT_EQ(json_of(dir / "summary.json").at("runs"), json_of(ref / "summary.json").at("runs"));
  expect_whole_runs(json_of(dir / "summary.json").at("mpi"), 2, 2);
}

TEST(Mpi, LifelongHandsEachSeedToARankWithTheSameNumbers) {
  Scratch s;
  const nlohmann::json p1 = {{"name", "paper"}, {"mirror", false}, {"reverse_yaw", false}, {"goal", "center"},
                             {"object", nullptr}, {"max_generations", 2}};
  nlohmann::json p2 = p1;
  p2["name"] = "mirrored";
  p2["mirror"] = true;
  const fs::path schedule = s.path / "schedule.json";
  atomic_write_file(schedule, nlohmann::json{{"format", "anv1 lifelong schedule"}, {"version", 1}, {"phases", {p1, p2}}}.dump());
  const std::string run = "lifelong --perception oracle --pop 8 --seeds 3 --threads 1 --quiet --schedule '" +
                          schedule.string() + "'";
  const fs::path ref = s.path / "ref", dir = s.path / "np2";
  ASSERT_EQ(run_job(0, run + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(2, run + " --mpi --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (int seed = 1; seed <= 3; ++seed)
    for (const char* unit : {"_carried_1-paper.csv", "_carried_2-mirrored.csv", "_scratch_2-mirrored.csv"}) {
      const std::string f = "seed" + std::to_string(seed) + unit;
      EXPECT_EQ(csv_without_seconds(dir / f), csv_without_seconds(ref / f)) << f;
    }
  EXPECT_EQ(json_of(dir / "summary.json").at("phases"), json_of(ref / "summary.json").at("phases"));
  EXPECT_EQ(read_file(dir / "report.md"), read_file(ref / "report.md"));
  expect_whole_runs(json_of(dir / "summary.json").at("mpi"), 2, 3);
  // Resumed with seed 2's last unit gone: only seed 2 goes to a rank; the finished seeds are read back.
  fs::remove(dir / "seed2_scratch_2-mirrored.csv");
  fs::remove(dir / "seed2_scratch_2-mirrored.checkpoint.bin");
  const CliResult resumed = run_job(2, "lifelong --mpi --quiet --resume '" + dir.string() + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_EQ(csv_without_seconds(dir / "seed2_scratch_2-mirrored.csv"), csv_without_seconds(ref / "seed2_scratch_2-mirrored.csv"));
  EXPECT_EQ(json_of(dir / "summary.json").at("phases"), json_of(ref / "summary.json").at("phases"));
  const auto ranks = json_of(dir / "summary.json").at("mpi").at("rank_of_run").get<std::vector<int>>();
  ASSERT_EQ(ranks.size(), 3u);
  EXPECT_EQ(ranks[0], -1);
  EXPECT_GE(ranks[1], 0);
  EXPECT_EQ(ranks[2], -1);
}

TEST(Mpi, ReproduceHandsItsRunsToTheRanksWithTheSameNumbers) {
  Scratch s;
  const std::string run = "reproduce --seeds 2 --generations 2 --center-seeds 1 --perception oracle --threads 1 --quiet";
  const fs::path ref = s.path / "ref", dir = s.path / "np2";
  ASSERT_EQ(run_job(0, run + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(2, run + " --mpi --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_compare(dir / "flappy", ref / "flappy", 2);
  const nlohmann::json a = json_of(ref / "summary.json").at("center"), b = json_of(dir / "summary.json").at("center");
  ASSERT_EQ(a.at("experiments").size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a["experiments"][i]["generations"], b["experiments"][i]["generations"]) << i;
    EXPECT_EQ(a["experiments"][i]["closing_check"], b["experiments"][i]["closing_check"]) << i;
  }
  EXPECT_EQ(csv_without_seconds(dir / "center" / "right_seed1" / "generations.csv"),
            csv_without_seconds(ref / "center" / "right_seed1" / "generations.csv"));
  expect_whole_runs(json_of(dir / "flappy" / "summary.json").at("mpi"), 2, 4);
  expect_whole_runs(b.at("mpi"), 2, 3);
}

// A fault on rank 1 when it receives its second whole run (run=1): one line of ours, a non-zero exit, in
// bounded time; every run whose files reached rank 0 is kept as it was, and `--resume` (on
// `resume_ranks` ranks, 0: without MPI) runs the rest to the numbers of an unbroken comparison.
void check_whole_run_fault(const std::string& fault, const std::string& words, int resume_ranks,
                           const std::string& env = "") {
  Scratch s;
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  ASSERT_EQ(run_job(0, kCompare + " --seeds 4 --out '" + ref.string() + "'").code, 0);
  double seconds = 0;
  const CliResult r =
      run_job(2, kCompare + " --seeds 4 --mpi --out '" + dir.string() + "'", "ANV1_MPI_TEST_FAULT=" + fault + " " + env,
              &seconds);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.code, 124) << "timed out: the job hung";
  EXPECT_LT(seconds, 40.0) << "the job took too long to end";
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find(words), std::string::npos) << lines[0];
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  // A comparison's run writes its CSV when it ends: the runs with one are the finished ones. Rank 1's first
  // run came back before it was handed the second, so at least that one is kept.
  std::map<std::string, std::string> kept;  // checkpoint name -> bytes
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".csv") {
      const std::string stem = e.path().stem().string();
      kept[stem + ".checkpoint.bin"] = read_file(dir / (stem + ".checkpoint.bin"));
    }
  EXPECT_GE(kept.size(), 1u);
  EXPECT_LT(kept.size(), 8u) << "every run finished: the fault did not fire";
  // Resumed on the ranks (the finished runs are not handed out again) or without MPI.
  const CliResult resumed = run_job(resume_ranks, "flappy compare --quiet --resume '" + dir.string() + "'" +
                                                      (resume_ranks ? " --mpi" : ""));
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  expect_same_compare(dir, ref, 4);
  for (const auto& [name, bytes] : kept) EXPECT_TRUE(read_file(dir / name) == bytes) << name << " was run again";
  if (resume_ranks) {
    const auto rank_of = json_of(dir / "summary.json").at("mpi").at("rank_of_run").get<std::vector<int>>();
    EXPECT_EQ(static_cast<std::size_t>(std::count(rank_of.begin(), rank_of.end(), -1)), kept.size())
        << "the finished runs are not run again";
  }
}

TEST(Mpi, AWholeRunThatThrowsOnRank1EndsTheJobWithOneLineAndKeepsTheFinishedRuns) {
  check_whole_run_fault("throw:rank=1:run=1", "anv1: error: rank 1: fault injected by ANV1_MPI_TEST_FAULT in run 1 of rank 1", 2);
}

TEST(Mpi, ARankKilledDuringWholeRunsKeepsTheFinishedRunsForResume) {
  check_whole_run_fault("kill:rank=1:run=1", "anv1: error: the MPI job was ended from outside (a rank died", 0);
}

// Rank 0's own share failing: a resumed sweep of 2 runs on 2 ranks, the worker handed the first (seed 4)
// and rank 0 the second (seed 5), whose checkpoint is damaged. The failure on rank 0's run thread ends
// the job with rank 0's one line (bad input: exit 2) in bounded time, the worker's run with it.
TEST(Mpi, ARunThatFailsOnRank0ItselfEndsTheJobWithOneLine) {
  Scratch s;
  const std::string run = "center --perception oracle --generations 3 --converge-count 15 --threads 1 --quiet";
  const fs::path dir = s.path / "sweep";
  ASSERT_EQ(run_job(0, run + " --seeds 2 --first-seed 4 --out '" + dir.string() + "'").code, 0);
  for (const char* seed : {"seed4", "seed5"}) fs::remove(dir / seed / "summary.json");
  fs::remove(dir / "summary.json");
  std::string damaged = read_file(dir / "seed5" / "checkpoint.bin");
  damaged[damaged.size() / 2] = static_cast<char>(damaged[damaged.size() / 2] ^ 0x5a);
  atomic_write_file(dir / "seed5" / "checkpoint.bin", damaged);
  double seconds = 0;
  const CliResult r = run_job(2, "center --quiet --mpi --resume '" + dir.string() + "'", "", &seconds);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_LT(seconds, 40.0) << "the job took too long to end";
  const std::vector<std::string> lines = diagnostic_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find((dir / "seed5" / "checkpoint.bin").string()), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("rank 1"), std::string::npos) << "not rank 0's own failure: " << lines[0];
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

// A worker that hangs (SIGSTOP on receiving its second run) rather than dies: it stops saying it is
// alive, and rank 0 ends the job once the stall timeout (2 s here) passes, keeping the finished runs
// (rank 0 has run all the others meanwhile: the one left is resumed without MPI).
TEST(Mpi, AWorkerThatHangsDuringWholeRunsEndsTheJobAtTheStallTimeout) {
  check_whole_run_fault("stop:rank=1:run=1", "anv1: error: rank 1 holding 1 run(s) sent nothing for 2 s; the job is ended", 0,
                        "ANV1_MPI_STALL_TIMEOUT=2");
}

// Runs longer than the stall timeout are not a stall: a worker with runs going says it is alive. One seed,
// two runs on 2 ranks, the worker's ANv1 run (population 100, 60 generations) about 1 s against 0.5 s.
TEST(Mpi, WholeRunsLongerThanTheStallTimeoutAreNotAStall) {
  Scratch s;
  const std::string run = "flappy compare --generations 60 --pop 100 --max-frames 3000 --threads 1 --quiet --seeds 1";
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  ASSERT_EQ(run_job(0, run + " --out '" + ref.string() + "'").code, 0);
  const CliResult r = run_job(2, run + " --mpi --out '" + dir.string() + "'", "ANV1_MPI_STALL_TIMEOUT=0.5");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_compare(dir, ref, 1);
  const nlohmann::json m = json_of(dir / "summary.json").at("mpi");
  const auto rank_of = m.at("rank_of_run").get<std::vector<int>>();
  const auto seconds = m.at("seconds_per_run").get<std::vector<double>>();
  double worker_longest = 0;
  for (std::size_t i = 0; i < rank_of.size(); ++i)
    if (rank_of[i] == 1) worker_longest = std::max(worker_longest, seconds[i]);
  EXPECT_GT(worker_longest, 0.5) << "no run of the worker outlasted the timeout: " << m.dump();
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
