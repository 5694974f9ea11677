// --algo anv2 and the --anv2-* flags (flappy train/compare, center, track, lifelong): bad values named by
// flag before any write, --help ranges, config.json, resume (exact, refusing another algorithm, and of a
// folder written before --algo existed), the same numbers at 1, 2 and 3 threads, and compare's keys.
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

// Oracle perception: fast, and the strategy's numbers are what these cases test.
const std::string kCenter = "center --algo anv2 --perception oracle --seed 3 --converge-count 15 --quiet ";

}  // namespace

TEST(Anv2Flags, BadValuesNameTheFlagAndCreateNothing) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --out '" + dir.string() + "'";
  expect_one_line_error(run_cli(kCenter + "--anv2-elite 0" + out), 2, "--anv2-elite must be in 1..1000000, got 0");
  expect_one_line_error(run_cli(kCenter + "--anv2-without memory,luck" + out), 2,
                        "--anv2-without: no mechanism 'luck' (one of reevaluation, hypermutation, immigrants, "
                        "diversity, memory)");
  expect_one_line_error(run_cli(kCenter + "--anv2-change-immigrants 2" + out), 2,
                        "--anv2-change-immigrants must be in [0, 1], got 2");
  expect_one_line_error(run_cli(kCenter + "--anv2-stagnation -1" + out), 2, "--anv2-stagnation must be in 0..1000000");
  expect_one_line_error(run_cli("track --anv2-immigrants -1" + out), 2, "--anv2-immigrants must be in 0..1000000");
  expect_one_line_error(run_cli("lifelong --algo anv3" + out), 2, "--algo must be one of anv1, anv2, got 'anv3'");
  expect_one_line_error(run_cli("flappy train --algo anv2 --pop 8 --anv2-stagnation -2" + out), 2,
                        "--anv2-stagnation must be in 0..1000000, got -2");
  expect_one_line_error(run_cli("flappy compare --algo batchu" + out), 2, "--algo must be one of anv1, anv2");
  EXPECT_FALSE(fs::exists(dir));
  // ANv1 runs do not check the ANv2 settings; ANv2's defaults fit the smallest population (2).
  EXPECT_EQ(run_cli("center --perception oracle --anv2-elite 0 --generations 1 --quiet --out '" +
                    (s.path / "anv1").string() + "'")
                .code,
            0);
  const CliResult small = run_cli("center --algo anv2 --perception oracle --pop 2 --converge-count 2 --generations 2 "
                                  "--quiet --out '" + (s.path / "small").string() + "'");
  EXPECT_EQ(small.code, 0) << small.err;
}

TEST(Anv2Flags, HelpStatesTheRangesAndTheMechanisms) {
  for (const std::string command : {"center", "track", "lifelong", "flappy train", "flappy compare"}) {
    const std::string help = run_cli(command + " --help").out;
    EXPECT_NE(help.find("--algo"), std::string::npos) << command;
    EXPECT_NE(help.find("reevaluation, hypermutation, immigrants, diversity, memory"), std::string::npos) << command;
    EXPECT_NE(help.find("--anv2-elite"), std::string::npos) << command;
  }
  const std::string help = run_cli("center --help").out;
  const std::size_t line = help.find("  --anv2-elite ");
  ASSERT_NE(line, std::string::npos);
  EXPECT_NE(help.substr(line, help.find("\n  -", line + 1) - line).find("must be in 1..1000000"), std::string::npos)
      << help.substr(line, 300);
}

TEST(Anv2Flags, TheSameRunAtOneTwoAndThreeThreads) {
  Scratch s;
  const std::string run = kCenter + "--dof 2 --start top-left --generations 6 ";
  const fs::path one = s.path / "t1";
  ASSERT_EQ(run_cli(run + "--threads 1 --out '" + one.string() + "'").code, 0);
  for (int t : {2, 3}) {
    const fs::path dir = s.path / ("t" + std::to_string(t));
    const CliResult r = run_cli(run + "--threads " + std::to_string(t) + " --out '" + dir.string() + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(csv_without_seconds(dir / "generations.csv"), csv_without_seconds(one / "generations.csv")) << t;
    EXPECT_TRUE(read_file(dir / "champion.genome") == read_file(one / "champion.genome")) << t;
  }
}

TEST(Anv2Flags, ConfigRecordsTheAlgorithmAndResumeIsExactAndRefusesAnother) {
  Scratch s;
  const fs::path whole = s.path / "whole", half = s.path / "half";
  const std::string run = kCenter + "--dof 2 --start bottom-right --anv2-without diversity --anv2-elite 2 ";
  ASSERT_EQ(run_cli(run + "--generations 6 --out '" + whole.string() + "'").code, 0);
  ASSERT_EQ(run_cli(run + "--generations 3 --out '" + half.string() + "'").code, 0);
  const nlohmann::json c = json_of(half / "config.json");
  EXPECT_EQ(c["algo"], "anv2");
  EXPECT_EQ(c["anv2_without"], nlohmann::json::array({"diversity"}));
  EXPECT_EQ(c["anv2_elite"], 2);
  EXPECT_EQ(json_of(half / "summary.json")["algo"], "anv2");
  expect_one_line_error(run_cli("center --resume '" + half.string() + "' --algo anv1"), 2,
                        "--algo anv1 conflicts with the run");
  expect_one_line_error(run_cli("center --resume '" + half.string() + "' --anv2-elite 3"), 2,
                        "--anv2-elite 3 conflicts with the run");
  const CliResult r = run_cli("center --quiet --resume '" + half.string() + "' --generations 6");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(half / "generations.csv"), csv_without_seconds(whole / "generations.csv"));
  EXPECT_TRUE(read_file(half / "champion.genome") == read_file(whole / "champion.genome"));
}

TEST(Anv2Flags, AFolderFromBeforeAlgoResumesAsAnv1) {
  // track and lifelong may default to anv2; a folder their older build wrote ran ANv1.
  Scratch s;
  const fs::path dir = s.path / "old";
  ASSERT_EQ(run_cli("track --algo anv1 --perception oracle --generations 1 --converge-count 15 --trials 1 --steps 5 "
                    "--check-episodes 1 --threads 1 --quiet --out '" + dir.string() + "'")
                .code,
            0);
  nlohmann::json c = json_of(dir / "config.json");
  for (const char* k : {"algo", "anv2_without", "anv2_elite", "anv2_immigrants", "anv2_change_immigrants", "anv2_stagnation"})
    c.erase(k);
  atomic_write_file(dir / "config.json", c.dump(2));
  const CliResult r = run_cli("track --quiet --resume '" + dir.string() + "' --generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_of(dir / "config.json")["algo"], "anv1");
  EXPECT_EQ(json_of(dir / "summary.json")["generations"], 2);
}

TEST(Anv2Flags, FlappyTrainResumesExactlyAndCompareNamesItsKeysAndFiles) {
  Scratch s;
  const std::string train = "flappy train --algo anv2 --pop 10 --max-frames 150 --threads 1 --seed 5 --quiet ";
  const fs::path whole = s.path / "whole", half = s.path / "half";
  ASSERT_EQ(run_cli(train + "--generations 4 --out '" + whole.string() + "'").code, 0);
  ASSERT_EQ(run_cli(train + "--generations 2 --out '" + half.string() + "'").code, 0);
  ASSERT_EQ(run_cli("flappy train --quiet --resume '" + half.string() + "' --generations 4").code, 0);
  EXPECT_EQ(csv_without_seconds(half / "generations.csv"), csv_without_seconds(whole / "generations.csv"));
  EXPECT_EQ(read_file(half / "champion.genome"), read_file(whole / "champion.genome"));

  const fs::path cmp = s.path / "cmp";
  const CliResult r = run_cli("flappy compare --algo anv2 --seeds 1 --pop 10 --generations 2 --max-frames 100 "
                              "--threads 1 --quiet --out '" + cmp.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(cmp / "anv2_seed1.csv"));
  EXPECT_TRUE(fs::exists(cmp / "batchu_seed1.csv"));
  const nlohmann::json sum = json_of(cmp / "summary.json");
  EXPECT_TRUE(sum.contains("anv2_final_normalized_score_median"));
  EXPECT_TRUE(sum["learning"].contains("anv2"));
  EXPECT_FALSE(sum["learning"].contains("anv1"));
  EXPECT_EQ(json_of(cmp / "config.json")["algo"], "anv2");
}

}  // namespace anv1::robustness
