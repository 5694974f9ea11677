// `anv1 lifelong`: bad flags and bad schedule files are refused before anything is written; a run
// killed part way resumes to the result of a run never stopped; --resume refuses another setting;
// the run end to end with LocNet in the loop writes what the README promises.
#include <nlohmann/json.hpp>

#include "background.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

using nlohmann::json;

// Two short phases: the paper's world, then the camera mirrored.
json two_phases(int max_generations) {
  json p1 = {{"name", "paper"}, {"mirror", false}, {"reverse_yaw", false}, {"goal", "center"},
             {"object", nullptr}, {"max_generations", max_generations}};
  json p2 = p1;
  p2["name"] = "mirrored";
  p2["mirror"] = true;
  p2["starts"] = {"right"};
  return {{"format", "anv1 lifelong schedule"}, {"version", 1}, {"phases", {p1, p2}}};
}

fs::path write_schedule(const fs::path& dir, const json& j) {
  const fs::path p = dir / "schedule.json";
  atomic_write_file(p, j.dump(2));
  return p;
}

// The summary without what a clock or the invocation decides (results do not depend on --threads).
json timeless(json summary) {
  for (const char* k : {"evaluation_seconds", "seconds", "command_line", "threads"}) summary.erase(k);
  return summary;
}

const std::string kOracle = "--perception oracle --pop 8 --converge-count 4 --threads 1 --quiet ";

}  // namespace

TEST(Lifelong, BadFlagsAreRefusedBeforeAnyWrite) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --out '" + dir.string() + "'";
  expect_one_line_error(run_cli("lifelong --seeds 0" + out), 2, "--seeds must be in 1..1000, got 0");
  expect_one_line_error(run_cli("lifelong --pop 15 --converge-count 16" + out), 2,
                        "--converge-count must be in 1..15, got 16");
  expect_one_line_error(run_cli("lifelong --increment 0" + out), 2, "--increment must be in (0, 45] degrees, got 0");
  expect_one_line_error(run_cli("lifelong --hidden 0" + out), 2, "--hidden must be in 1..1024, got 0");
  expect_one_line_error(run_cli("lifelong --perception eyes" + out), 2, "--perception");
  expect_one_line_error(run_cli("lifelong --seeds 1"), 2, "--out DIR is required (or --resume DIR)");
  expect_one_line_error(run_cli("lifelong --model '" + (s.path / "no.json").string() + "'" + out), 2, "no.json");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Lifelong, BadScheduleFilesAreRefusedWithTheFieldAndNothingIsWritten) {
  Scratch s;
  const fs::path dir = s.path / "none";
  const std::string out = " --out '" + dir.string() + "'";
  expect_one_line_error(run_cli("lifelong --schedule '" + (s.path / "missing.json").string() + "'" + out), 2,
                        "--schedule '");
  json bad = two_phases(3);
  bad["phases"][1]["goal"] = "up";
  const fs::path file = write_schedule(s.path, bad);
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli("lifelong --schedule '" + file.string() + "'" + out), 2,
                        "phases[1].goal must be center or left-third, got 'up'");
  atomic_write_file(file, "{\"format\": \"anv1 lifelong schedule\", \"version\": 1, \"phases\": [");
  expect_one_line_error(run_cli("lifelong --schedule '" + file.string() + "'" + out), 2, "not valid JSON");
  bad = two_phases(3);
  bad["phases"][0]["mirrored"] = true;
  write_schedule(s.path, bad);
  expect_one_line_error(run_cli("lifelong --schedule '" + file.string() + "'" + out), 2,
                        "phases[0] has an unknown key 'mirrored'");
  EXPECT_FALSE(fs::exists(dir));
}

TEST(Lifelong, AnObjectThatCannotBePlacedIsRefusedBeforeAnyWrite) {
  Scratch s;
  json bad = two_phases(3);
  // A 1.6 m box half a metre from the camera fills more than the view: no start can hold it.
  bad["phases"][1]["object"] = {{"shape", "box"}, {"half_size", {0.8, 0.8, 0.8}}, {"rgb", {0.8, 0.1, 0.1}},
                                {"texture", "none"}};
  const fs::path file = write_schedule(s.path, bad), dir = s.path / "run";
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli("lifelong --schedule '" + file.string() + "' " + kOracle + "--out '" + dir.string() + "'"), 2,
                        "schedule '" + file.string() + "': phases[1].object cannot be placed for the right start");
  EXPECT_FALSE(fs::exists(dir));
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(Lifelong, HelpNamesTheScheduleAndTheScratchRuns) {
  const CliResult r = run_cli("lifelong --help");
  ASSERT_EQ(r.code, 0);
  for (const char* flag : {"--schedule", "--seeds", "--no-scratch", "--resume", "--threads", "--out"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  // The checked ranges are stated, and the negative flag reads as its name.
  for (const char* range : {"Population size; must be in 2..1000000", "(10 -> hidden -> 3); must be in 1..1024",
                            "starts; must be in 1..1000", "pixels; must be in 8..1024"})
    EXPECT_NE(r.out.find(range), std::string::npos) << range;
  EXPECT_EQ(r.out.find("{false}"), std::string::npos) << r.out;
}

TEST(Lifelong, AKilledRunResumesToTheResultOfOneNeverStopped) {
  Scratch s;
  const fs::path file = write_schedule(s.path, two_phases(12));
  const std::string common = "lifelong --schedule '" + file.string() + "' --seeds 3 " + kOracle;
  const fs::path whole = s.path / "whole", cut = s.path / "cut";
  ASSERT_EQ(run_cli(common + "--out '" + whole.string() + "'").code, 0);

  Background run({"lifelong", "--schedule", file.string(), "--seeds", "3", "--perception", "oracle", "--pop", "8",
                  "--converge-count", "4", "--threads", "1", "--quiet", "--out", cut.string()},
                 s.path, "cut");
  ASSERT_TRUE(run.started());
  // Killed once its first unit has saved a generation: the rest of the work is still to do.
  ASSERT_TRUE(within(60s, [&] { return fs::exists(cut / "seed1_carried_1-paper.checkpoint.bin"); })) << run.err();
  run.signal(SIGKILL);
  ASSERT_EQ(run.wait(10s), 128 + SIGKILL) << "the run ended before it could be killed: " << run.err();
  EXPECT_FALSE(fs::exists(cut / "summary.json"));

  const CliResult r = run_cli("lifelong --quiet --resume '" + cut.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(timeless(json_of(cut / "summary.json")), timeless(json_of(whole / "summary.json")));
  for (const auto& e : fs::directory_iterator(whole)) {
    if (e.path().extension() != ".csv") continue;
    EXPECT_EQ(csv_without_seconds(cut / e.path().filename()), csv_without_seconds(e.path())) << e.path().filename();
  }
  // A finished run resumed reads its units back and writes the same summary again.
  ASSERT_EQ(run_cli("lifelong --quiet --resume '" + cut.string() + "'").code, 0);
  EXPECT_EQ(timeless(json_of(cut / "summary.json")), timeless(json_of(whole / "summary.json")));
}

TEST(Lifelong, ResumeRefusesAnotherSettingAndKeepsTheScheduleItStartedWith) {
  Scratch s;
  const fs::path file = write_schedule(s.path, two_phases(2));
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli("lifelong --schedule '" + file.string() + "' --seeds 1 " + kOracle + "--out '" + dir.string() + "'").code, 0);
  const std::string before = tree_hash(dir), resume = "lifelong --quiet --resume '" + dir.string() + "' ";
  expect_one_line_error(run_cli(resume + "--seeds 2"), 2, "--seeds 2 conflicts with the run");
  expect_one_line_error(run_cli(resume + "--pop 9"), 2, "--pop 9 conflicts with the run");
  expect_one_line_error(run_cli(resume + "--out '" + (s.path / "x").string() + "'"), 2,
                        "--resume DIR continues DIR; do not also give --out");
  EXPECT_EQ(tree_hash(dir), before);
  // Editing the user's file after the start changes nothing: the run kept its own copy.
  atomic_write_file(file, "not json");
  ASSERT_EQ(run_cli(resume).code, 0);
  EXPECT_EQ(json_of(dir / "schedule.json")["phases"].size(), 2u);
}

TEST(Lifelong, EndToEndWithLocNetWritesTheSummaryTheReportAndThePicture) {
  Scratch s;
  const fs::path file = write_schedule(s.path, two_phases(3));
  const fs::path dir = s.path / "run";
  const CliResult r = run_cli("lifelong --schedule '" + file.string() + "' --seeds 1 --pop 6 --converge-count 3 "
                              "--threads 2 --out '" + dir.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json summary = json_of(dir / "summary.json");
  ASSERT_EQ(summary["phases"].size(), 2u);
  for (const json& p : summary["phases"]) {
    for (const char* key : {"name", "generations_to_recover", "scratch_generations", "converged", "scratch_converged"})
      EXPECT_TRUE(p.contains(key)) << key;
    EXPECT_EQ(p["converged"].size(), 1u);
    ASSERT_FALSE(p["perception_accuracy"].is_null());
    EXPECT_GT(p["perception_accuracy"].get<double>(), 0.8);  // LocNet sees the mirrored frames too
  }
  EXPECT_EQ(summary["perception"], "locnet");
  EXPECT_EQ(summary["phases"][0]["generations_to_recover"], summary["phases"][0]["scratch_generations"]);
  EXPECT_NE(read_file(dir / "report.md").find("| 2. mirrored |"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "lifelong_fitness.png"));
  EXPECT_TRUE(fs::exists(dir / "seed1_scratch_2-mirrored.csv"));
  EXPECT_NE(r.err.find("2. mirrored"), std::string::npos) << r.err;  // the lines for a person: stderr
  EXPECT_EQ(json::parse(r.out), summary) << "stdout is summary.json's content, one line";
}

}  // namespace anv1::robustness
