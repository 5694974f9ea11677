// Run folders resume as
// configured, refuse what they would ignore or overwrite, and never end in a folder nothing can continue.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

// A small, fast Flappy run; `extra` adds flags.
std::string train(const fs::path& dir, const std::string& extra) {
  return "flappy train --pop 6 --max-frames 100 --threads 1 --quiet --out '" + dir.string() + "' " + extra;
}

// Data rows of a generations.csv.
int csv_rows(const fs::path& p) { return line_count(read_file(p)) - 1; }

// Pretends the run in `dir` was started with a limit of `generations` and killed where it stopped.
void raise_recorded_limit(const fs::path& dir, const std::string& key, int generations) {
  nlohmann::json c = json_of(dir / "config.json");
  c[key] = generations;
  atomic_write_file(dir / "config.json", c.dump(2));
}

// A pid no process has: a child that has exited and been reaped.
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

}  // namespace

// a 6-generation run killed at 2 continues to 6 (not to the default 75 nor one generation).
TEST(RunFolders, ResumeWithoutGenerationsContinuesAsConfigured) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 2")).code, 0);
  raise_recorded_limit(dir, "generations", 6);
  const CliResult r = run_cli("flappy train --quiet --resume '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_rows(dir / "generations.csv"), 6);
  EXPECT_EQ(json_of(dir / "summary.json")["generations"], 6);
  EXPECT_EQ(json_of(dir / "config.json")["generations"], 6);
}

// an explicit --generations extends the run and config.json records the new limit.
TEST(RunFolders, ResumeWithGenerationsExtendsAndRecordsIt) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 2")).code, 0);
  ASSERT_EQ(run_cli("flappy train --quiet --resume '" + dir.string() + "' --generations 4").code, 0);
  EXPECT_EQ(csv_rows(dir / "generations.csv"), 4);
  EXPECT_EQ(json_of(dir / "config.json")["generations"], 4);
  // Resumed again without the flag, it is done: the recorded limit is 4, not the default 75.
  ASSERT_EQ(run_cli("flappy train --quiet --resume '" + dir.string() + "'").code, 0);
  EXPECT_EQ(csv_rows(dir / "generations.csv"), 4);
}

// a limit below the generations already run is refused, and the folder is left as it was.
TEST(RunFolders, ResumeRefusesALimitBelowTheGenerationsRun) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 3")).code, 0);
  const std::string before = tree_hash(dir);
  expect_one_line_error(run_cli("flappy train --resume '" + dir.string() + "' --generations 2"), 2,
                        "--generations 2 is below the 3 generations");
  EXPECT_EQ(tree_hash(dir), before);
}

// `center --resume --generations N` sets the new limit (it used to be ignored).
TEST(RunFolders, CenterResumeHonoursTheOldMaxGenerationsAlias) {
  Scratch s;
  const fs::path dir = s.path / "center";
  const std::string common = "center --perception oracle --pop 4 --converge-count 4 --threads 1 ";
  ASSERT_EQ(run_cli(common + "--max-generations 1 --out '" + dir.string() + "'").code, 0);
  ASSERT_FALSE(json_of(dir / "summary.json")["converged"].get<bool>()) << "precondition: seed 1 does not converge in generation 0";
  const CliResult r = run_cli("center --resume '" + dir.string() + "' --max-generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const int gens = json_of(dir / "summary.json")["generations"].get<int>();
  EXPECT_EQ(gens, 2);
  EXPECT_EQ(json_of(dir / "config.json")["generations"], 2);
}

// --seed, --pop, --algo given with --resume that differ from the run's are refused, not ignored.
TEST(RunFolders, ResumeRefusesConflictingSettings) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 1 --seed 3")).code, 0);
  const std::string before = tree_hash(dir), resume = "flappy train --resume '" + dir.string() + "' ";
  expect_one_line_error(run_cli(resume + "--seed 4"), 2, "--seed 4 conflicts with the run");
  expect_one_line_error(run_cli(resume + "--pop 20"), 2, "started with pop = 6");
  expect_one_line_error(run_cli(resume + "--algo batchu"), 2, "--algo batchu conflicts");
  EXPECT_EQ(tree_hash(dir), before);
  // The same value is no conflict.
  EXPECT_EQ(run_cli(resume + "--seed 3 --pop 6 --quiet").code, 0);
}

// a run killed in generation 0 (config.json, no checkpoint) resumes from generation 0 and gives
// the uninterrupted run's numbers.
TEST(RunFolders, RunKilledInGenerationZeroResumes) {
  Scratch s;
  const fs::path a = s.path / "a", b = s.path / "b";
  ASSERT_EQ(run_cli(train(a, "--generations 2")).code, 0);
  ASSERT_EQ(run_cli(train(b, "--generations 2")).code, 0);
  for (const char* f : {"checkpoint.bin", "generations.csv", "champion.genome", "summary.json", "learning_curve.png"})
    fs::remove(b / f);
  expect_one_line_error(run_cli(train(b, "--generations 2")), 2, "use --resume");
  const CliResult r = run_cli("flappy train --quiet --resume '" + b.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(a / "generations.csv"), csv_without_seconds(b / "generations.csv"));
}

// a bad value is refused before anything is created, so no dead-end folder is left.
TEST(RunFolders, BadValuesCreateNoFolder) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli("flappy train --threads 100000 --out '" + dir.string() + "'"), 2, "--threads must be in 1..1024");
  expect_one_line_error(run_cli("reproduce --seeds 2000 --out '" + dir.string() + "'"), 2, "--seeds must be in");
  expect_one_line_error(run_cli("center --threads 5000 --out '" + dir.string() + "'"), 2,
                        "--threads must be in 1..1024, got 5000");
  expect_one_line_error(run_cli("reproduce --threads 5000 --out '" + dir.string() + "'"), 2,
                        "--threads must be in 1..1024, got 5000");
  EXPECT_FALSE(fs::exists(dir));
}

// a folder holding a run's output file, even without config.json, is not written to.
TEST(RunFolders, NewRunRefusesAFolderHoldingOutputs) {
  Scratch s;
  const fs::path dir = s.path / "mine";
  fs::create_directories(dir);
  atomic_write_file(dir / "summary.json", "{\"mine\": true}\n");
  const std::string before = tree_hash(dir);
  expect_one_line_error(run_cli(train(dir, "--generations 1")), 2, "already holds summary.json");
  expect_one_line_error(
      run_cli("flappy compare --seeds 1 --generations 1 --pop 4 --max-frames 50 --out '" + dir.string() + "'"), 2,
      "already holds summary.json");
  EXPECT_EQ(tree_hash(dir), before);
}

// temporaries of killed writers are removed when a run folder is resumed; a living
// process's temporary and files that only look alike are kept.
TEST(RunFolders, ResumeRemovesDeadProcessesTemporaries) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 1")).code, 0);
  const std::string dead = std::to_string(dead_pid()), alive = std::to_string(::getpid());
  for (const std::string& f : {".checkpoint.bin.tmp." + dead, ".generations.csv.tmp." + dead + ".7",
                               ".summary.json.tmp." + alive, ".notes.tmp.x" + dead, "checkpoint.bin.tmp." + dead})
    atomic_write_file(dir / f, "partial");
  ASSERT_EQ(run_cli("flappy train --quiet --resume '" + dir.string() + "' --generations 2").code, 0);
  EXPECT_FALSE(fs::exists(dir / (".checkpoint.bin.tmp." + dead)));
  EXPECT_FALSE(fs::exists(dir / (".generations.csv.tmp." + dead + ".7")));
  EXPECT_TRUE(fs::exists(dir / (".summary.json.tmp." + alive)));
  EXPECT_TRUE(fs::exists(dir / (".notes.tmp.x" + dead)));
  EXPECT_TRUE(fs::exists(dir / ("checkpoint.bin.tmp." + dead)));
}

// a centering run uses min(--threads, population) workers, not one world per thread asked for.
TEST(RunFolders, CenterWorkersAreAtMostThePopulation) {
  Scratch s;
  const fs::path dir = s.path / "center";
  const CliResult r = run_cli("center --perception oracle --pop 4 --converge-count 4 --generations 1 "
                              "--threads 1024 --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_of(dir / "summary.json")["threads"], 4);
}

}  // namespace anv1::robustness

namespace anv1::robustness {

// with both experiments skipped there is nothing to reproduce: refused, nothing created.
TEST(RunFolders, ReproduceRefusesSkippingEverything) {
  Scratch s;
  const fs::path dir = s.path / "r";
  expect_one_line_error(run_cli("reproduce --skip-flappy --skip-center --out '" + dir.string() + "'"), 2,
                        "leaves no experiment to run");
  EXPECT_FALSE(fs::exists(dir));
}

// a comparison far smaller than the paper's neither meets nor misses its claim.
TEST(RunFolders, SmallComparisonDoesNotAssessTheClaim) {
  Scratch s;
  const fs::path dir = s.path / "cmp";
  const CliResult r =
      run_cli("flappy compare --seeds 1 --generations 2 --pop 2 --max-frames 50 --threads 1 --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json summary = json_of(dir / "summary.json");
  EXPECT_TRUE(summary["claim_met"].is_null()) << summary["claim_met"];
  EXPECT_EQ(summary["claim_assessed"], false);
  EXPECT_NE(summary["claim_assessment"].get<std::string>().find("not assessed: 1 seed(s), population 2"),
            std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(r.out)["claim_met"].is_null()) << r.out;
}

}  // namespace anv1::robustness

namespace anv1::robustness {

// a run's champion.genome replays, by default, the game it scored in; summary.json's replay
// command (quoted, so a folder with a space pastes back) plays the same game.
TEST(RunFolders, PlayReplaysTheChampionsOwnGame) {
  Scratch s;
  const fs::path dir = s.path / "my run";
  // Seed 2's champion comes from generation 5 and scores 32 on generation 0's pipes.
  ASSERT_EQ(run_cli("flappy train --pop 10 --generations 6 --max-frames 1000 --seed 2 --threads 1 --quiet --out '" +
                    dir.string() + "'").code, 0);
  const nlohmann::json summary = json_of(dir / "summary.json");
  ASSERT_GT(summary["champion_generation"].get<int>(), 0) << "pick a run whose champion is not generation 0's";
  const CliResult r = run_cli("flappy play --genome '" + (dir / "champion.genome").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json played = nlohmann::json::parse(r.out);
  EXPECT_EQ(played["fitness"].get<double>(), summary["champion_fitness"].get<double>()) << r.out;
  EXPECT_EQ(played["generation"], summary["champion_generation"]);
  const std::string replay = summary["replay"].get<std::string>();
  ASSERT_EQ(replay.rfind("anv1 ", 0), 0u) << replay;
  const CliResult again = run_cli(replay.substr(5));
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(again.out)["fitness"], played["fitness"]);
}

}  // namespace anv1::robustness

namespace anv1::robustness {

// a population too large to hold is refused up front with the numbers, not a bare bad_alloc,
// and nothing is created.
TEST(RunFolders, TrainRefusesAPopulationTooLargeForMemory) {
  Scratch s;
  const fs::path dir = s.path / "big";
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli("flappy train --hidden 4096 --pop 100000 --out '" + dir.string() + "'");
  expect_one_line_error(r, 2, "a 3-4096-1");
  EXPECT_NE(r.err.find("20481 parameters) with --pop 100000 needs about 38.2 GiB"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("over the limit of 8.0 GiB"), std::string::npos) << r.err;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10)) << "allocated before refusing?";
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace anv1::robustness

namespace anv1::robustness {

// an interrupted comparison (its runs stopped at generation 2 of 3) continues with --resume and
// gives the uninterrupted comparison's numbers; a run never started starts.
TEST(RunFolders, CompareResumesAnInterruptedComparison) {
  Scratch s;
  const fs::path a = s.path / "a", b = s.path / "b";
  const std::string common = "flappy compare --seeds 2 --pop 6 --max-frames 200 --threads 2 ";
  ASSERT_EQ(run_cli(common + "--generations 3 --out '" + a.string() + "'").code, 0);
  ASSERT_EQ(run_cli(common + "--generations 2 --out '" + b.string() + "'").code, 0);
  raise_recorded_limit(b, "generations", 3);
  for (const char* f : {"summary.json", "compare.png", "batchu_seed2.csv", "batchu_seed2.checkpoint.bin"})
    fs::remove(b / f);
  expect_one_line_error(run_cli("flappy compare --resume '" + b.string() + "' --pop 8"), 2,
                        "--pop 8 conflicts with the run");
  const std::string started = read_file(b / "anv1_seed1.csv");
  const CliResult r = run_cli("flappy compare --threads 2 --resume '" + b.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  // Continued from its checkpoint, not rerun: its first two rows keep their measured seconds.
  EXPECT_EQ(read_file(b / "anv1_seed1.csv").substr(0, started.size()), started);
  for (const char* f : {"anv1_seed1.csv", "anv1_seed2.csv", "batchu_seed1.csv", "batchu_seed2.csv"})
    EXPECT_EQ(csv_without_seconds(a / f), csv_without_seconds(b / f)) << f;
  EXPECT_EQ(json_of(a / "summary.json")["ratio"], json_of(b / "summary.json")["ratio"]);
  // The learning statistics come from the histories, whole also for the runs that resumed.
  EXPECT_EQ(json_of(a / "summary.json")["learning"], json_of(b / "summary.json")["learning"]);
  EXPECT_EQ(json_of(b / "summary.json")["learning"]["anv1"]["generations_to_capable"]["50"].size(), 2u);
}

// `reproduce --resume DIR` keeps what finished and completes the rest.
TEST(RunFolders, ReproduceResumesAnInterruptedRun) {
  Scratch s;
  const fs::path a = s.path / "a", b = s.path / "b";
  const std::string common = "reproduce --skip-center --seeds 1 --generations 2 --threads 2 ";
  ASSERT_EQ(run_cli(common + "--out '" + a.string() + "'").code, 0);
  ASSERT_EQ(run_cli(common + "--out '" + b.string() + "'").code, 0);
  for (const char* f : {"summary.json", "report.md", "flappy/summary.json", "flappy/compare.png",
                        "flappy/batchu_seed1.csv", "flappy/batchu_seed1.checkpoint.bin"})
    fs::remove(b / f);
  expect_one_line_error(run_cli(common + "--out '" + b.string() + "'"), 2, "use --resume");
  expect_one_line_error(run_cli("reproduce --skip-center --seeds 3 --resume '" + b.string() + "'"), 2,
                        "--seeds 3 conflicts with the run");
  const CliResult r = run_cli("reproduce --skip-center --threads 2 --resume '" + b.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(b / "report.md"));
  EXPECT_EQ(csv_without_seconds(a / "flappy/batchu_seed1.csv"), csv_without_seconds(b / "flappy/batchu_seed1.csv"));
  EXPECT_EQ(json_of(a / "summary.json")["flappy"]["ratio"], json_of(b / "summary.json")["flappy"]["ratio"]);
  EXPECT_EQ(json_of(a / "summary.json")["flappy"]["learning"], json_of(b / "summary.json")["flappy"]["learning"]);
  // report.md embeds the comparison's learning table.
  EXPECT_NE(read_file(b / "report.md").find("| passed >= 50 pipes in some generation |"), std::string::npos);
}

}  // namespace anv1::robustness
