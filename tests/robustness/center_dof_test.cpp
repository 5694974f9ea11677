// `anv1 center --dof`: bad values and starts only two axes can centre are refused before anything is
// written; config.json records dof; --resume refuses a different --dof and reads a folder from before
// --dof existed as the 1-DOF run it was.
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {
const std::string kSmall = "--perception oracle --pop 4 --converge-count 4 --threads 1 ";
}  // namespace

TEST(CenterDof, BadDofStartAndRewardAreRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --out '" + dir.string() + "'";
  expect_one_line_error(run_cli("center --dof 3" + out), 2, "--dof must be in 1..2, got 3");
  expect_one_line_error(run_cli("center --dof 0" + out), 2, "--dof must be in 1..2, got 0");
  expect_one_line_error(run_cli("center --dof two" + out), 2, "--dof");
  expect_one_line_error(run_cli("center --start top-left" + out), 2,
                        "--start must be left, center or right with dof 1 (the others need dof 2), got 'top-left'");
  expect_one_line_error(run_cli("center --dof 1 --start bottom" + out), 2, "--start must be left, center or right");
  expect_one_line_error(run_cli("center --dof 2 --reward left-third" + out), 2,
                        "--reward must be center with dof 2, got left-third");
  expect_one_line_error(run_cli("center --dof 2 --start up" + out), 2,
                        "--start must be one of left, center, right, top-left, top, top-right, bottom-left, bottom, "
                        "bottom-right, got 'up'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(CenterDof, HelpGivesTheRangeFromTheCheck) {
  const CliResult r = run_cli("center --help");
  ASSERT_EQ(r.code, 0);
  const auto at = r.out.find("--dof");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("must be in 1..2", at), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("top-left", r.out.find("--start")), std::string::npos) << r.out;
}

TEST(CenterDof, ConfigRecordsDofAndResumeRefusesAnother) {
  Scratch s;
  const fs::path dir = s.path / "two";
  ASSERT_EQ(run_cli("center --dof 2 --start top " + kSmall + "--generations 1 --out '" + dir.string() + "'").code, 0);
  EXPECT_EQ(json_of(dir / "config.json")["dof"], 2);
  EXPECT_EQ(json_of(dir / "config.json")["start"], "top");
  EXPECT_EQ(json_of(dir / "summary.json")["dof"], 2);
  EXPECT_EQ(json_of(dir / "summary.json")["closing_check"].size(), 9u);  // every cell with two axes
  ASSERT_FALSE(json_of(dir / "summary.json")["converged"].get<bool>()) << "precondition: the fixed seed does not converge in generation 0";
  const std::string before = tree_hash(dir), resume = "center --resume '" + dir.string() + "' ";
  expect_one_line_error(run_cli(resume + "--dof 1"), 2, "--dof 1 conflicts with the run");
  expect_one_line_error(run_cli(resume + "--start bottom"), 2, "--start bottom conflicts with the run");
  EXPECT_EQ(tree_hash(dir), before);
  const CliResult r = run_cli(resume + "--dof 2 --generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_of(dir / "summary.json")["generations"], 2);
  EXPECT_EQ(json_of(dir / "config.json")["dof"], 2);
}

// A folder written before --dof (no "dof") and before --generations (its limit as "max_generations")
// resumes as the 1-DOF run it was, under the limit it recorded or a new one.
TEST(CenterDof, AFolderFromBeforeDofResumesAsOneDof) {
  Scratch s;
  const fs::path dir = s.path / "old";
  ASSERT_EQ(run_cli("center " + kSmall + "--generations 1 --out '" + dir.string() + "'").code, 0);
  ASSERT_FALSE(json_of(dir / "summary.json")["converged"].get<bool>()) << "precondition: the fixed seed does not converge in generation 0";
  nlohmann::json c = json_of(dir / "config.json");
  ASSERT_EQ(c["dof"], 1);
  c.erase("dof");
  c["max_generations"] = c["generations"];
  c.erase("generations");
  atomic_write_file(dir / "config.json", c.dump(2));
  expect_one_line_error(run_cli("center --resume '" + dir.string() + "' --dof 2"), 2, "--dof 2 conflicts with the run");
  expect_one_line_error(run_cli("center --resume '" + dir.string() + "' --pop 5"), 2, "--pop 5 conflicts with the run");
  const CliResult same = run_cli("center --resume '" + dir.string() + "' --quiet");
  ASSERT_EQ(same.code, 0) << same.err;
  EXPECT_EQ(json_of(dir / "summary.json")["generations"], 1);  // the recorded limit, read back
  const CliResult r = run_cli("center --resume '" + dir.string() + "' --generations 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json config = json_of(dir / "config.json");
  EXPECT_EQ(config["dof"], 1);
  EXPECT_EQ(config["generations"], 2);
  EXPECT_FALSE(config.contains("max_generations"));
  EXPECT_EQ(json_of(dir / "summary.json")["generations"], 2);
  EXPECT_EQ(json_of(dir / "summary.json")["closing_check"].size(), 3u);
}

}  // namespace anv1::robustness

namespace anv1::robustness {

TEST(CenterDof, NaoSimRefusesARowStartItsKinematicBackendCannotShow) {
  expect_one_line_error(run_cli("nao sim --backend kinematic --start top-left --listen tcp://127.0.0.1:0 --duration 1"), 2,
                        "--start top-left needs --backend mujoco");
}

}  // namespace anv1::robustness
