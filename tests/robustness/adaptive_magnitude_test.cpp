// --adaptive-magnitude, --magnitude-min/-max (flappy train, center) and their --anv1-* twins (flappy compare):
// bad values named by flag, --help ranges, config.json and resume (also of a run folder written before
// the flags existed), refused conflicts, and the mutation_magnitude column only when the option is on.
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

std::string train(const fs::path& dir, const std::string& extra) {
  return "flappy train --pop 8 --max-frames 150 --threads 1 --quiet --out '" + dir.string() + "' " + extra;
}
std::string compare(const fs::path& dir, const std::string& extra) {
  return "flappy compare --seeds 1 --pop 6 --generations 2 --max-frames 100 --threads 1 --out '" +
         dir.string() + "' " + extra;
}
std::string header(const fs::path& csv) {
  const std::string text = read_file(csv);
  return text.substr(0, text.find('\n'));
}
// The requirement "--flag must be <requirement>, got ..." names, as --help of `command` must state it.
void expect_help_states(const std::string& command, const std::string& flag, const std::string& requirement) {
  const std::string help = run_cli(command + " --help").out;
  const std::size_t line = help.find("  " + flag + " ");
  ASSERT_NE(line, std::string::npos) << flag;
  const std::size_t next = help.find("\n  -", line + 1);
  EXPECT_NE(help.substr(line, next - line).find(requirement), std::string::npos) << help.substr(line, next - line);
}

}  // namespace

TEST(AdaptiveMagnitude, BadBoundsNameTheFlagAndCreateNothing) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli(train(dir, "--adaptive-magnitude --magnitude-min 0")), 2,
                        "--magnitude-min must be finite and > 0, got 0");
  expect_one_line_error(run_cli(train(dir, "--magnitude-max 0.1")), 2, "--magnitude-max must be in [1, 1000000], got 0.1");
  expect_one_line_error(run_cli(train(dir, "--magnitude-min 2 --magnitude-max 1")), 2,
                        "--magnitude-max must be in [2, 1000000], got 1");
  // The starting magnitude must lie inside the bounds when it adapts (only then).
  expect_one_line_error(run_cli(train(dir, "--adaptive-magnitude --mutation-magnitude 50")), 2,
                        "--mutation-magnitude must be in [1, 9], got 50");
  expect_one_line_error(run_cli(compare(dir, "--anv1-magnitude-min -1")), 2,
                        "--anv1-magnitude-min must be finite and > 0, got -1");
  expect_one_line_error(run_cli(compare(dir, "--anv1-magnitude-max 1e7")), 2,
                        "--anv1-magnitude-max must be in [1, 1000000], got ");
  expect_one_line_error(run_cli(compare(dir, "--anv1-adaptive-magnitude --anv1-mutation-magnitude 0.1")), 2,
                        "--anv1-mutation-magnitude must be in [1, 9], got 0.1");
  EXPECT_FALSE(fs::exists(dir));
  expect_help_states("flappy train", "--magnitude-min", "must be finite and > 0");
  expect_help_states("flappy train", "--magnitude-max", "must be in [1, 1000000]");
  expect_help_states("flappy compare", "--anv1-magnitude-min", "must be finite and > 0");
  expect_help_states("flappy compare", "--anv1-magnitude-max", "must be in [1, 1000000]");
}

TEST(AdaptiveMagnitude, TrainRecordsItResumesExactlyAndAddsTheColumnOnlyWhenOn) {
  Scratch s;
  const fs::path on = s.path / "on", half = s.path / "half", off = s.path / "off";
  const std::string flags = "--adaptive-magnitude --magnitude-min 0.5 --magnitude-max 12 --seed 4";
  ASSERT_EQ(run_cli(train(on, flags + " --generations 4")).code, 0);
  const nlohmann::json c = json_of(on / "config.json");
  EXPECT_EQ(c["adaptive_magnitude"], true);
  EXPECT_EQ(c["magnitude_min"], 0.5);
  EXPECT_EQ(c["magnitude_max"], 12.0);
  const std::string h = header(on / "generations.csv");
  EXPECT_NE(h.find(",mutation_magnitude,mutation_resistance,seconds"), std::string::npos) << h;
  // Generation 0's offspring have not been bred: it shows the starting magnitude.
  const std::string csv = read_file(on / "generations.csv");
  const std::string row0 = csv.substr(csv.find('\n') + 1, csv.find('\n', csv.find('\n') + 1) - csv.find('\n') - 1);
  EXPECT_NE(row0.find(",3,0.95,"), std::string::npos) << row0;

  // Stopped at 2 and resumed (the flags come back from config.json) gives the uninterrupted run.
  ASSERT_EQ(run_cli(train(half, flags + " --generations 2")).code, 0);
  const CliResult r = run_cli("flappy train --quiet --resume '" + half.string() + "' --generations 4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(on / "generations.csv"), csv_without_seconds(half / "generations.csv"));
  EXPECT_EQ(read_file(on / "champion.genome"), read_file(half / "champion.genome"));

  // Off (the default): the columns a run always had.
  ASSERT_EQ(run_cli(train(off, "--seed 4 --generations 1")).code, 0);
  EXPECT_EQ(header(off / "generations.csv"),
            "generation,best,normalized_score,min,best_pipes,mean_pipes,frames,bird_frames,mutation_resistance,seconds");
  EXPECT_EQ(json_of(off / "config.json")["adaptive_magnitude"], false);
}

TEST(AdaptiveMagnitude, ResumeRefusesAConflictingSetting) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli(train(dir, "--generations 1")).code, 0);
  const std::string before = tree_hash(dir), resume = "flappy train --resume '" + dir.string() + "' ";
  expect_one_line_error(run_cli(resume + "--adaptive-magnitude"), 2,
                        "--adaptive-magnitude true conflicts with the run");
  expect_one_line_error(run_cli(resume + "--magnitude-max 10"), 2, "started with magnitude_max = 9");
  EXPECT_EQ(tree_hash(dir), before);
  const fs::path cmp = s.path / "cmp";
  ASSERT_EQ(run_cli(compare(cmp, "--anv1-adaptive-magnitude")).code, 0);
  const std::string cmp_before = tree_hash(cmp);
  expect_one_line_error(run_cli("flappy compare --resume '" + cmp.string() + "' --anv1-magnitude-min 2"), 2,
                        "started with anv1_magnitude_min = 1");
  EXPECT_EQ(tree_hash(cmp), cmp_before);
}

// A run folder from a build before these flags (config.json without their keys) resumes as it ran:
// with the constant magnitude; giving --adaptive-magnitude with it is a conflict, not ignored.
TEST(AdaptiveMagnitude, AnOlderRunFolderWithoutTheKeysResumesWithTheDefaults) {
  Scratch s;
  const fs::path full = s.path / "full", old = s.path / "old";
  ASSERT_EQ(run_cli(train(full, "--generations 3")).code, 0);
  ASSERT_EQ(run_cli(train(old, "--generations 2")).code, 0);
  nlohmann::json c = json_of(old / "config.json");
  for (const char* key : {"adaptive_magnitude", "magnitude_min", "magnitude_max"}) c.erase(key);
  atomic_write_file(old / "config.json", c.dump(2));
  expect_one_line_error(run_cli("flappy train --resume '" + old.string() + "' --adaptive-magnitude"), 2,
                        "started with adaptive_magnitude = false");
  const CliResult r = run_cli("flappy train --quiet --resume '" + old.string() + "' --generations 3");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(full / "generations.csv"), csv_without_seconds(old / "generations.csv"));

  const fs::path cmp = s.path / "cmp";
  ASSERT_EQ(run_cli(compare(cmp, "")).code, 0);
  nlohmann::json cc = json_of(cmp / "config.json");
  for (const char* key : {"anv1_adaptive_magnitude", "anv1_magnitude_min", "anv1_magnitude_max"}) cc.erase(key);
  atomic_write_file(cmp / "config.json", cc.dump(2));
  const CliResult rc = run_cli("flappy compare --resume '" + cmp.string() + "'");
  ASSERT_EQ(rc.code, 0) << rc.err;
}

TEST(AdaptiveMagnitude, CompareRunsAnv1WithItAndLeavesTheBaselineAlone) {
  Scratch s;
  const fs::path dir = s.path / "cmp";
  ASSERT_EQ(run_cli(compare(dir, "--anv1-adaptive-magnitude --anv1-magnitude-max 9")).code, 0);
  EXPECT_EQ(json_of(dir / "config.json")["anv1_adaptive_magnitude"], true);
  EXPECT_EQ(json_of(dir / "config.json")["anv1_magnitude_max"], 9.0);
  EXPECT_NE(header(dir / "anv1_seed1.csv").find(",mutation_magnitude,"), std::string::npos);
  EXPECT_EQ(header(dir / "batchu_seed1.csv").find("mutation_magnitude"), std::string::npos);
}

// `anv1 center --adaptive-magnitude`: the range must hold the starting magnitude (0.5); the column and
// config.json keys appear only when on; a stopped run resumes to the uninterrupted one; a folder from
// before the flags resumes with the constant magnitude and refuses the flag.
TEST(AdaptiveMagnitude, CenterTakesItWithTheSameRulesAsFlappyTrain) {
  Scratch s;
  const std::string small = "center --perception oracle --pop 6 --converge-count 6 --threads 1 --seed 3 ";
  const fs::path none = s.path / "none";
  expect_one_line_error(run_cli(small + "--adaptive-magnitude --magnitude-max 0.1 --out '" + none.string() + "'"), 2,
                        "--magnitude-max must be >= 0.5 (the starting magnitude), got 0.1");
  expect_one_line_error(run_cli(small + "--adaptive-magnitude --magnitude-min 0.6 --out '" + none.string() + "'"), 2,
                        "--magnitude-min must be <= 0.5 (the starting magnitude), got 0.6");
  EXPECT_FALSE(fs::exists(none));
  const fs::path on = s.path / "on", half = s.path / "half", old = s.path / "old";
  const std::string flags = "--adaptive-magnitude --magnitude-min 0.1 --magnitude-max 2 ";
  ASSERT_EQ(run_cli(small + flags + "--generations 4 --out '" + on.string() + "'").code, 0);
  ASSERT_EQ(json_of(on / "summary.json")["generations"], 4) << "precondition: the fixed seed runs all 4 generations";
  EXPECT_NE(header(on / "generations.csv").find(",mutation_magnitude,mutation_resistance,seconds"), std::string::npos);
  EXPECT_EQ(json_of(on / "config.json")["magnitude_max"], 2.0);
  ASSERT_EQ(run_cli(small + flags + "--generations 2 --out '" + half.string() + "'").code, 0);
  ASSERT_EQ(run_cli("center --resume '" + half.string() + "' --generations 4").code, 0);
  EXPECT_EQ(csv_without_seconds(on / "generations.csv"), csv_without_seconds(half / "generations.csv"));
  expect_one_line_error(run_cli("center --resume '" + half.string() + "' --magnitude-min 0.2"), 2,
                        "started with magnitude_min = 0.1");

  ASSERT_EQ(run_cli(small + "--generations 1 --out '" + old.string() + "'").code, 0);
  EXPECT_EQ(header(old / "generations.csv").find("mutation_magnitude"), std::string::npos);
  nlohmann::json c = json_of(old / "config.json");
  for (const char* key : {"adaptive_magnitude", "magnitude_min", "magnitude_max"}) c.erase(key);
  atomic_write_file(old / "config.json", c.dump(2));
  expect_one_line_error(run_cli("center --resume '" + old.string() + "' --adaptive-magnitude"), 2,
                        "started with adaptive_magnitude = false");
  const CliResult r = run_cli("center --resume '" + old.string() + "' --generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_of(old / "config.json")["adaptive_magnitude"], false);
}

}  // namespace anv1::robustness
