// Item: a Flappy population at the top of the old --pop range trains without a crash and in linear
// cost (the broad phase used to pair every two birds: SIGSEGV at 100000, quadratic below).
#include "cli_case.hpp"

namespace anv1::robustness {

TEST(FlappyPopulation, OneHundredThousandBirdsTrainAGeneration) {
  Scratch s;
  const CliResult r = run_cli("flappy train --pop 100000 --generations 1 --max-frames 5 --threads 1 --quiet --out '" +
                              (s.path / "run").string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.path / "run" / "champion.genome"));
}

}  // namespace anv1::robustness
