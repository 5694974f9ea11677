// The exit-code rule on the cases that broke it: bad usage or bad input exits 2 in every command alike
// (a read-only --out, a malformed --mjcf, a flag given twice), with one line naming the cause.
#include "cli_case.hpp"

namespace anv1::robustness {

TEST(ExitCodes, AReadOnlyOutIsBadUsageForEveryRunCommand) {
  Scratch s;
  const fs::path ro = s.path / "readonly";
  fs::create_directories(ro);
  fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                          fs::perms::others_read | fs::perms::others_exec);
  for (const std::string command :
       {"flappy train --generations 1 --pop 6", "center --perception oracle --pop 8 --generations 1",
        "track --perception oracle --pop 8 --converge-count 4 --generations 1", "lifelong --perception oracle --pop 8 --seeds 1"}) {
    // The folder itself (it exists, empty, read-only), and a new folder inside it.
    CliResult r = run_cli_as_user(command + " --out '" + ro.string() + "'");
    expect_one_line_error(r, 2, "--out '" + ro.string() + "' is not writable");
    r = run_cli_as_user(command + " --out '" + (ro / "run").string() + "'");
    expect_one_line_error(r, 2, "--out '" + (ro / "run").string() + "' cannot be created");
    EXPECT_TRUE(fs::is_empty(ro)) << command;
  }
  fs::permissions(ro, fs::perms::owner_all, fs::perm_options::add);
}

TEST(ExitCodes, AMalformedMjcfIsBadInputAndCreatesNothing) {
  Scratch s;
  const fs::path mjcf = s.path / "scene.xml", dir = s.path / "data";
  atomic_write_file(mjcf, "<mujoco><worldbody><geom type='box'");
  expect_one_line_error(run_cli("dataset --count 2 --mjcf '" + mjcf.string() + "' --out '" + dir.string() + "'"), 2,
                        "--mjcf: cannot load '" + mjcf.string() + "'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(ExitCodes, AFlagGivenTwiceIsNamedOnce) {
  expect_one_line_error(run_cli("flappy train --seed 1 --seed 2 --out x"), 2, "--seed is given 2 times; give it once");
  EXPECT_FALSE(fs::exists("x"));
}

}  // namespace anv1::robustness
