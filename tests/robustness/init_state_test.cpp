// `flappy train --init-state FILE`: a run that starts from a saved strategy goes on exactly as the run it
// came from, and every file that cannot be such a start is refused in one line before anything is written.
#include <nlohmann/json.hpp>

#include "anv1/evolve/loop.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

std::string train(const fs::path& dir, const std::string& extra, const std::string& pop = "--pop 8") {
  return "flappy train " + pop + " --max-frames 300 --threads 1 --seed 5 --quiet --out '" + dir.string() + "' " + extra;
}

// The data rows of a CSV without seconds, from row `first` on (0 = the first data row).
std::string rows_from(const fs::path& csv, int first) {
  const std::string all = csv_without_seconds(csv);
  std::size_t at = all.find('\n') + 1;  // past the header
  for (int i = 0; i < first; ++i) at = all.find('\n', at) + 1;
  return all.substr(at);
}

}  // namespace

// Three generations, then --init-state from the checkpoint to six: generations 3..5 are the uninterrupted
// run's, numbered as they were.
TEST(InitState, FromACheckpointContinuesAsTheUninterruptedRun) {
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "full", "--generations 6")).code, 0);
  ASSERT_EQ(run_cli(train(s.path / "first", "--generations 3")).code, 0);
  const CliResult r = run_cli(train(s.path / "rest", "--generations 6 --init-state '" +
                                                        (s.path / "first" / "checkpoint.bin").string() + "'"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rows_from(s.path / "rest" / "generations.csv", 0), rows_from(s.path / "full" / "generations.csv", 3));
  const auto config = nlohmann::json::parse(read_file(s.path / "rest" / "config.json"));
  EXPECT_EQ(config["init_generation"], 3);
  EXPECT_TRUE(fs::exists(s.path / "rest" / "init_state.bin"));
}

// The state alone (what Python's Anv1Strategy.save writes) starts the same run as the checkpoint holding it.
TEST(InitState, FromAStrategyStateFileContinuesTheSame) {
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "full", "--generations 5")).code, 0);
  ASSERT_EQ(run_cli(train(s.path / "first", "--generations 2")).code, 0);
  const std::string state = read_strategy_state(s.path / "first" / "checkpoint.bin");
  atomic_write_file(s.path / "state.bin", state);
  const CliResult r = run_cli(train(s.path / "rest", "--generations 5 --init-state '" + (s.path / "state.bin").string() + "'"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rows_from(s.path / "rest" / "generations.csv", 0), rows_from(s.path / "full" / "generations.csv", 2));
}

// Killed in its first generation (config.json and init_state.bin, no checkpoint), --resume starts over from
// the saved state, not from a fresh population.
TEST(InitState, ResumeBeforeTheFirstCheckpointStartsFromTheSavedState) {
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "first", "--generations 2")).code, 0);
  const fs::path rest = s.path / "rest";
  ASSERT_EQ(run_cli(train(rest, "--generations 4 --init-state '" + (s.path / "first" / "checkpoint.bin").string() + "'")).code, 0);
  const std::string finished = rows_from(rest / "generations.csv", 0);
  for (const char* f : {"checkpoint.bin", "generations.csv", "summary.json", "champion.genome", "learning_curve.png"})
    fs::remove(rest / f);
  const CliResult r = run_cli("flappy train --quiet --threads 1 --resume '" + rest.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(rows_from(rest / "generations.csv", 0), finished);
}

// Each refusal: exit 2, one line naming the problem, no run folder.
TEST(InitState, RefusesWhatCannotStartThisRun) {
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "first", "--generations 3")).code, 0);
  const std::string ckpt = (s.path / "first" / "checkpoint.bin").string();
  atomic_write_file(s.path / "junk.bin", std::string(64, 'x'));
  struct Case {
    std::string flags, words;
  };
  const std::vector<Case> cases = {
      {"--generations 3 --init-state '" + ckpt + "'", "leaves nothing to run"},
      {"--generations 6 --pop 9 --init-state '" + ckpt + "'", "state has population 8, this run uses 9"},
      {"--generations 6 --hidden 20 --init-state '" + ckpt + "'", "net, this run uses 3-20-1"},
      {"--generations 6 --algo batchu --init-state '" + ckpt + "'", "state is for strategy 'anv1', not 'batchu'"},
      {"--generations 6 --init-state '" + (s.path / "junk.bin").string() + "'", "neither an anv1 strategy state nor a checkpoint"},
      {"--generations 6 --init-state '" + (s.path / "missing.bin").string() + "'", "missing.bin"},
      {"--generations 6 --init-state '" + (s.path / "first" / "champion.genome").string() + "'", "neither"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.flags);
    const bool sets_pop = c.flags.find("--pop") != std::string::npos;
    const CliResult r = run_cli(train(s.path / "new", c.flags, sets_pop ? "" : "--pop 8"));
    expect_one_line_error(r, 2, c.words);
    EXPECT_FALSE(fs::exists(s.path / "new"));
  }
}

// --init-state begins a run; --resume continues one as it began: both at once is refused.
TEST(InitState, RefusedWithResume) {
  Scratch s;
  ASSERT_EQ(run_cli(train(s.path / "first", "--generations 2")).code, 0);
  const std::string before = tree_hash(s.path / "first");
  const CliResult r = run_cli("flappy train --quiet --resume '" + (s.path / "first").string() + "' --init-state '" +
                              (s.path / "first" / "checkpoint.bin").string() + "'");
  expect_one_line_error(r, 2, "--init-state starts a new run");
  EXPECT_EQ(tree_hash(s.path / "first"), before);
}

}  // namespace anv1::robustness
