// One writer per output folder: while one anv1 holds a folder (a run, a resume, a dataset, play's
// frames), every other command that would write there is refused with one line (exit 2) and the folder
// is left as it was; racing runs on one new folder end with exactly one run in it; a killed run's lock
// goes with it, so that its folder resumes.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "background.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

// The lock another process would hold: flock on the folder, as the CLI takes it.
struct HeldLock {
  explicit HeldLock(const fs::path& dir) : fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY)) {
    locked = fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  }
  ~HeldLock() {
    if (fd >= 0) ::close(fd);
  }
  int fd;
  bool locked = false;
};

const std::string kInUse = "is in use by another anv1 run; wait for it to end or choose another ";

}  // namespace

TEST(FolderLock, EveryCommandThatWritesAFolderIsRefusedWhileAnotherHoldsIt) {
  Scratch s;
  const fs::path dir = s.path / "held";
  fs::create_directories(dir);
  HeldLock held(dir);
  ASSERT_TRUE(held.locked);
  const std::string out = " --out '" + dir.string() + "'";
  for (const std::string command :
       {"flappy train --generations 2 --pop 6", "flappy compare --seeds 1 --generations 1 --pop 4",
        "center --perception oracle --pop 8 --generations 1", "track --perception oracle --pop 8 --converge-count 4 --generations 1",
        "lifelong --perception oracle --pop 8 --seeds 1", "reproduce --seeds 1", "dataset --count 2"}) {
    const CliResult r = run_cli(command + out);
    expect_one_line_error(r, 2, "--out '" + dir.string() + "' " + kInUse + "--out");
    EXPECT_TRUE(fs::is_empty(dir)) << command;
  }
  // flappy play's --frames folder too.
  const fs::path trained = s.path / "trained";
  ASSERT_EQ(run_cli("flappy train --generations 1 --pop 6 --threads 1 --quiet --out '" + trained.string() + "'").code, 0);
  expect_one_line_error(run_cli("flappy play --genome '" + (trained / "champion.genome").string() + "' --max-frames 20 --frames '" +
                                dir.string() + "'"),
                        2, "--frames '" + dir.string() + "' " + kInUse + "--frames");
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(FolderLock, AResumeIsRefusedWhileTheRunGoesOnAndAcceptedOnceItIsKilled) {
  Scratch s;
  const fs::path dir = s.path / "run";
  Background run({"flappy", "train", "--generations", "100000", "--threads", "1", "--quiet", "--out", dir.string()}, s.path,
                 "run");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(within(60s, [&] { return fs::exists(dir / "checkpoint.bin"); })) << run.err();
  // A second new run and a resume of the running one, both while it writes.
  expect_one_line_error(run_cli("flappy train --generations 2 --out '" + dir.string() + "'"), 2, kInUse + "--out");
  expect_one_line_error(run_cli("flappy train --resume '" + dir.string() + "'"), 2,
                        "--resume '" + dir.string() + "' " + kInUse + "--resume");
  run.signal(SIGKILL);
  ASSERT_EQ(run.wait(10s), 128 + SIGKILL);
  // The kernel dropped the killed run's lock: its folder resumes, here to a limit one generation past
  // the rows it wrote (the checkpoint is at most that far behind), so that the resume ends.
  const int rows = line_count(text_of(dir / "generations.csv")) - 1;
  const CliResult r =
      run_cli("flappy train --quiet --resume '" + dir.string() + "' --generations " + std::to_string(rows + 1));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "summary.json"));
}

TEST(FolderLock, RunsStartedTogetherOnOneFolderLeaveOneRun) {
  Scratch s;
  for (int pair = 0; pair < 6; ++pair) {
    const fs::path dir = s.path / ("pair" + std::to_string(pair));
    std::vector<std::unique_ptr<Background>> runs;
    for (const char* seed : {"1", "2"})
      runs.push_back(std::make_unique<Background>(
          std::vector<std::string>{"flappy", "train", "--generations", "3", "--pop", "6", "--seed", seed, "--threads", "1",
                                   "--quiet", "--out", dir.string()},
          s.path, "pair" + std::to_string(pair) + "-" + seed));
    int ok = 0, refused = 0;
    for (auto& r : runs) {
      const int code = r->wait(60s);
      ok += code == 0;
      refused += code == 2;
    }
    EXPECT_EQ(ok, 1) << "pair " << pair << ": " << runs[0]->err() << " | " << runs[1]->err();
    EXPECT_EQ(refused, 1) << "pair " << pair;
    // The folder is the one run's: its config names the seed its summary reports.
    const nlohmann::json config = json_of(dir / "config.json"), summary = json_of(dir / "summary.json");
    EXPECT_EQ(nlohmann::json::array({config.at("seed")}), summary.at("seeds")) << "pair " << pair;
  }
}

}  // namespace anv1::robustness
