// Item: every file read is bounded and refuses what is not a regular file (a device, a FIFO, a folder).
#include <sys/stat.h>

#include <chrono>

#include "cli_case.hpp"

namespace anv1::robustness {

TEST(BadFiles, PlayRefusesDevZeroAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  const CliResult r = run_cli("flappy play --genome /dev/zero");
  expect_one_line_error(r, 2, "is not a regular file");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(20)) << "read /dev/zero without a bound?";
}

TEST(BadFiles, PlayRefusesAFifoWithoutBlocking) {
  Scratch s;
  const fs::path fifo = s.path / "g.genome";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const CliResult r = run_cli("flappy play --genome '" + fifo.string() + "'");
  expect_one_line_error(r, 2, "is not a regular file");
}

TEST(BadFiles, PlayRefusesAFolderAndAMissingFile) {
  Scratch s;
  expect_one_line_error(run_cli("flappy play --genome '" + s.path.string() + "'"), 2, "is a folder");
  expect_one_line_error(run_cli("flappy play --genome '" + (s.path / "none.genome").string() + "'"), 2,
                        "cannot open");
}

TEST(BadFiles, ClassifyRefusesDevZero) {
  expect_one_line_error(run_cli("locnet classify /dev/zero"), 2, "is not a regular file");
}

}  // namespace anv1::robustness
