// `center --seeds N` and `track --seeds N`: the sweep's flags refused in one line before any write, a
// sweep's run being the single run of its seed, the sweep's own files, and --resume continuing every run
// (a started one from its checkpoint, a missing one from the start) to the numbers of an unbroken sweep.
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {
namespace {

const std::string kCenter = "center --perception oracle --converge-count 15 --threads 1 --quiet ";

}  // namespace

TEST(Sweep, BadSweepFlagsAreRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --out '" + dir.string() + "'";
  for (const char* command : {"center", "track"}) {
    const std::string c = std::string(command) + " --perception oracle ";
    expect_one_line_error(run_cli(c + "--seeds 1001" + out), 2, "--seeds must be in 0..1000, got 1001");
    expect_one_line_error(run_cli(c + "--seeds -1" + out), 2, "--seeds");
    expect_one_line_error(run_cli(c + "--seeds 2 --seed 3" + out), 2,
                          "--seed with --seeds: a sweep's seeds are --first-seed onwards; give --first-seed instead");
    expect_one_line_error(run_cli(c + "--first-seed 3" + out), 2, "--first-seed needs --seeds N (a sweep)");
    expect_one_line_error(run_cli(c + "--seeds 3 --first-seed 18446744073709551615" + out), 2, "--first-seed");
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Sweep, ASweepsRunIsTheSingleRunOfItsSeedAndTheSweepSumsThemUp) {
  Scratch s;
  const fs::path single = s.path / "single", sweep = s.path / "sweep";
  ASSERT_EQ(run_cli(kCenter + "--generations 2 --seed 8 --out '" + single.string() + "'").code, 0);
  const CliResult r = run_cli(kCenter + "--generations 2 --seeds 2 --first-seed 7 --out '" + sweep.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(sweep / "seed8" / "generations.csv"), csv_without_seconds(single / "generations.csv"));
  EXPECT_EQ(read_file(sweep / "seed8" / "champion.genome"), read_file(single / "champion.genome"));
  const nlohmann::json sum = json_of(sweep / "summary.json");
  ASSERT_EQ(sum.at("runs").size(), 2u);
  EXPECT_EQ(sum["runs"][1]["seed"], 8);
  EXPECT_EQ(sum["runs"][1]["generations"], json_of(single / "summary.json").at("generations"));
  EXPECT_EQ(sum["runs"][1]["champion_fitness"], json_of(single / "summary.json").at("champion_fitness"));
  EXPECT_EQ(sum.at("seeds"), nlohmann::json::array({7, 8}));
  EXPECT_EQ(sum.at("sweep"), (nlohmann::json{{"seeds", 2}, {"first_seed", 7}}));
  EXPECT_EQ(line_count(read_file(sweep / "sweep.csv")), 3);
  EXPECT_EQ(read_file(sweep / "sweep.png").substr(0, 4), "\x89PNG");
  EXPECT_EQ(json_of(sweep / "config.json").at("seeds"), 2);
}

TEST(Sweep, ResumeContinuesEveryRunToTheUnbrokenSweepsNumbers) {
  Scratch s;
  const fs::path ref = s.path / "ref", dir = s.path / "run";
  const std::string sweep = kCenter + "--seeds 3 --first-seed 4";
  ASSERT_EQ(run_cli(sweep + " --generations 4 --out '" + ref.string() + "'").code, 0);
  // Stopped after 2 generations of every run, and seed 6 never started.
  ASSERT_EQ(run_cli(sweep + " --generations 2 --out '" + dir.string() + "'").code, 0);
  fs::remove_all(dir / "seed6");
  const CliResult r = run_cli("center --quiet --generations 4 --resume '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* seed : {"seed4", "seed5", "seed6"})
    EXPECT_EQ(csv_without_seconds(dir / seed / "generations.csv"), csv_without_seconds(ref / seed / "generations.csv"))
        << seed;
  EXPECT_EQ(read_file(dir / "sweep.csv"), read_file(ref / "sweep.csv"));
  EXPECT_EQ(json_of(dir / "summary.json").at("runs"), json_of(ref / "summary.json").at("runs"));
}

TEST(Sweep, ATrackSweepReportsTheCentredFractionsOfEveryRun) {
  Scratch s;
  const fs::path dir = s.path / "run";
  const CliResult r = run_cli(
      "track --perception oracle --seeds 2 --generations 1 --check-episodes 2 --threads 1 --quiet --out '" +
      dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json sum = json_of(dir / "summary.json");
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(sum["runs"][k]["champion_centred_fraction"],
              json_of(dir / ("seed" + std::to_string(k + 1)) / "summary.json").at("centred_fraction"));
  EXPECT_TRUE(sum.contains("rule_centred_fraction_median")) << sum.dump();
}

}  // namespace anv1::robustness
