// --policy, --history and --memory-init (flappy train, track): bad values are refused in one line before anything is
// written; a recurrent run resumes exactly, refuses another policy, and its champion plays; a folder
// from before the flags resumes as the feedforward run it was.
#include "anv1/evolve/genome_io.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

const std::string kTrack = "track --perception oracle --pop 6 --converge-count 6 --check-episodes 2 --steps 10 "
                           "--threads 1 --quiet ";
const std::string kFlappy = "flappy train --pop 8 --hidden 4 --max-frames 150 --threads 1 --seed 3 --quiet ";

std::string out_flag(const fs::path& dir) { return " --out '" + dir.string() + "'"; }

}  // namespace

TEST(PolicyFlags, AnUnknownPolicyIsRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  for (const std::string cmd : {"track", "flappy train"})
    expect_one_line_error(run_cli(cmd + " --policy lstm" + out_flag(dir)), 2,
                          "--policy must be one of feedforward, recurrent, got 'lstm'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PolicyFlags, AHistoryOrMemoryInitOutOfRangeIsRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  expect_one_line_error(run_cli("track --history 17" + out_flag(dir)), 2, "--history must be in 0..16, got 17");
  expect_one_line_error(run_cli("flappy train --history -1" + out_flag(dir)), 2, "--history must be in 0..16, got -1");
  expect_one_line_error(run_cli("track --history two" + out_flag(dir)), 2, "--history");
  for (const std::string cmd : {"track", "flappy train"})
    expect_one_line_error(run_cli(cmd + " --memory-init -1" + out_flag(dir)), 2, "--memory-init must be in [0, 1000000], got -1");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PolicyFlags, ARecurrentTrackRunResumesExactlyAndRefusesAnotherPolicy) {
  Scratch s;
  const fs::path whole = s.path / "whole", half = s.path / "half";
  const std::string run = kTrack + "--policy recurrent --history 1 --motion walk --seed 4 ";
  ASSERT_EQ(run_cli(run + "--generations 4" + out_flag(whole)).code, 0);
  ASSERT_EQ(run_cli(run + "--generations 2" + out_flag(half)).code, 0);
  expect_one_line_error(run_cli("track --resume '" + half.string() + "' --policy feedforward"), 2,
                        "--policy feedforward conflicts with the run");
  const CliResult r = run_cli("track --quiet --resume '" + half.string() + "' --generations 4");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(half / "generations.csv"), csv_without_seconds(whole / "generations.csv"));
  EXPECT_EQ(read_file(half / "champion.genome"), read_file(whole / "champion.genome"));
  const nlohmann::json sum = json_of(whole / "summary.json");
  EXPECT_EQ(sum["policy"], "recurrent");
  EXPECT_EQ(sum["history"], 1);
  EXPECT_EQ(sum["network"], "13-10-3 tanh/linear recurrent history 1");
}

TEST(PolicyFlags, AFolderFromBeforeThePolicyFlagsResumesAsFeedforward) {
  Scratch s;
  const fs::path dir = s.path / "old";
  ASSERT_EQ(run_cli(kTrack + "--policy feedforward --generations 1" + out_flag(dir)).code, 0);
  nlohmann::json c = json_of(dir / "config.json");
  c.erase("policy");
  c.erase("history");
  c.erase("memory_init");
  atomic_write_file(dir / "config.json", c.dump(2));
  const CliResult r = run_cli("track --quiet --resume '" + dir.string() + "' --generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_of(dir / "config.json")["policy"], "feedforward");
  EXPECT_EQ(json_of(dir / "summary.json")["network"], "13-10-3 tanh/linear");
}

TEST(PolicyFlags, ARecurrentFlappyChampionRecordsItsMemoryAndPlays) {
  Scratch s;
  const fs::path dir = s.path / "run";
  const CliResult r = run_cli(kFlappy + "--policy recurrent --generations 2" + out_flag(dir));
  ASSERT_EQ(r.code, 0) << r.err;
  const GenomeFile g = load_genome(dir / "champion.genome");
  EXPECT_TRUE(g.shape.memory.recurrent);
  EXPECT_EQ(g.shape.layer_inputs(0), 3 + 4);
  const CliResult play =
      run_cli("flappy play --quiet --genome '" + (dir / "champion.genome").string() + "' --seed 3 --max-frames 150");
  EXPECT_EQ(play.code, 0) << play.err;
  // --memory-init draws the weights that read the memory: another initial population, another run.
  const fs::path loud = s.path / "loud";
  ASSERT_EQ(run_cli(kFlappy + "--policy recurrent --generations 2 --memory-init 1" + out_flag(loud)).code, 0);
  EXPECT_NE(read_file(loud / "champion.genome"), read_file(dir / "champion.genome"));
  EXPECT_EQ(json_of(loud / "config.json")["memory_init"], 1.0);
  // The resumed run of a recurrent policy is the uninterrupted one.
  const fs::path half = s.path / "half";
  ASSERT_EQ(run_cli(kFlappy + "--policy recurrent --generations 1" + out_flag(half)).code, 0);
  ASSERT_EQ(run_cli("flappy train --quiet --resume '" + half.string() + "' --generations 2").code, 0);
  EXPECT_EQ(read_file(half / "champion.genome"), read_file(dir / "champion.genome"));
}

}  // namespace anv1::robustness
