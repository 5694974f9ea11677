// Seed ranges that would wrap past 2^64 - 1 to seed 0 are refused before anything runs, on every
// command that takes --first-seed and --seeds; the last seed itself is a seed like any other.
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {
const std::string kLargest = "18446744073709551615";  // 2^64 - 1
}  // namespace

TEST(SeedRange, ARangePastTheLargestSeedIsRefused) {
  Scratch s;
  const fs::path dir = s.path / "run";
  for (const std::string command : {"lifelong", "flappy compare"}) {
    const CliResult r = run_cli(command + " --first-seed " + kLargest + " --seeds 2 --out '" + dir.string() + "'");
    expect_one_line_error(r, 2, "--first-seed " + kLargest + " with --seeds 2 runs past the largest seed (2^64 - 1)");
    EXPECT_FALSE(fs::exists(dir)) << command;
  }
  expect_one_line_error(run_cli("flappy compare --first-seed 18446744073709551606 --seeds 11 --out '" + dir.string() + "'"),
                        2, "runs past the largest seed");
}

TEST(SeedRange, TheLargestSeedRunsUnderItsOwnName) {
  Scratch s;
  const fs::path dir = s.path / "run";
  const CliResult r = run_cli("flappy compare --first-seed " + kLargest + " --seeds 1 --generations 1 --pop 4 --quiet --out '" +
                              dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / ("anv1_seed" + kLargest + ".csv")));
  EXPECT_FALSE(fs::exists(dir / "anv1_seed0.csv"));
}

}  // namespace anv1::robustness
