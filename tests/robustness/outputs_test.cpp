// One rule for every path a command writes (cli::check_new_file / check_new_folder):
// nothing of the user's is replaced, and a path that cannot be written is refused before any work.
#include <unistd.h>

#include <fstream>
#include <string>

#include "anv1/evolve/genome_io.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {
namespace {

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A labelled folder as `anv1 dataset` writes it; the images need not decode, because every output is
// checked before the first image is read.
fs::path labelled_folder(const fs::path& root) {
  const fs::path d = root / "data";
  fs::create_directories(d);
  write(d / "a.png", "not decoded before the output checks");
  write(d / "labels.csv", "file,class_id\na.png,3\n");
  return d;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(Outputs, DatasetOutRefusesAFolderThatHoldsFilesWithoutLabels) {
  Scratch s;
  const fs::path out = s.path / "mine";
  fs::create_directories(out);
  write(out / "000000.png", "my picture");
  write(out / "dataset.json", "{\"mine\": true}");
  const std::string before = tree_hash(out);
  expect_one_line_error(run_cli("dataset --count 2 --size 16 --out " + quoted(out)), 2,
                        "--out '" + out.string() + "' already exists; anv1 never overwrites");
  EXPECT_EQ(tree_hash(out), before);
}

TEST(Outputs, DatasetOutNamingAFileIsBadUsage) {
  Scratch s;
  write(s.path / "file", "mine");
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli("dataset --count 2 --size 16 --out " + quoted(s.path / "file")), 2,
                        "is a file, not a folder");
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(Outputs, DatasetOutMayBeAnEmptyFolder) {
  Scratch s;
  fs::create_directories(s.path / "empty");
  const CliResult r = run_cli("dataset --count 2 --size 16 --sheet 0 --threads 1 --out " + quoted(s.path / "empty"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(s.path / "empty" / "labels.csv"));
}

TEST(Outputs, ProbePngRefusesAnExistingFileBeforeConnecting) {
  Scratch s;
  write(s.path / "frame.png", "my frame");
  const std::string before = tree_hash(s.path);
  // Port 1 would fail to connect (exit 1): the refusal comes first.
  expect_one_line_error(run_cli("nao probe tcp://127.0.0.1:1 --timeout 100 --png " + quoted(s.path / "frame.png")), 2,
                        "--png '" + (s.path / "frame.png").string() + "' already exists; anv1 never overwrites");
  EXPECT_EQ(tree_hash(s.path), before);
  expect_one_line_error(run_cli("nao probe tcp://127.0.0.1:1 --timeout 100 --png " + quoted(s.path / "f.txt")), 2,
                        "--png must name a .png file");
  // --out, the old name of --png, is the same option.
  expect_one_line_error(run_cli("nao probe tcp://127.0.0.1:1 --timeout 100 --out " + quoted(s.path / "frame.png")), 2,
                        "--png '" + (s.path / "frame.png").string() + "' already exists; anv1 never overwrites");
}

TEST(Outputs, EvalRefusesAnExistingDefaultConfusionImage) {
  Scratch s;
  const fs::path d = labelled_folder(s.path);
  write(d / "locnet_confusion.png", "my earlier matrix");
  const std::string before = tree_hash(d);
  const CliResult r = run_cli("locnet eval " + quoted(d));
  expect_one_line_error(r, 2, "locnet_confusion.png' already exists; anv1 never overwrites (remove it or choose another --png)");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(tree_hash(d), before);
}

TEST(Outputs, EvalPngNamingAFolderOrATextFileIsRefusedBeforeEvaluating) {
  Scratch s;
  const fs::path d = labelled_folder(s.path);
  fs::create_directories(s.path / "folder");
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli("locnet eval " + quoted(d) + " --png " + quoted(s.path / "folder")), 2, "already exists");
  expect_one_line_error(run_cli("locnet eval " + quoted(d) + " --png " + quoted(s.path / "cm.txt")), 2,
                        "--png must name a .png file, got");
  expect_one_line_error(run_cli("locnet eval " + quoted(d) + " --png " + quoted(s.path / "no" / "cm.png")), 2,
                        "does not exist");
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(Outputs, EvalOnAReadOnlyDatasetIsRefusedBeforeEvaluating) {
  Scratch s;
  const fs::path d = labelled_folder(s.path);
  fs::permissions(d, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read | fs::perms::group_exec |
                         fs::perms::others_read | fs::perms::others_exec);
  const std::string before = tree_hash(d);
  // Root writes into a read-only folder anyway: the CLI runs as nobody then.
  const CliResult r = run_cli_as_user("locnet eval " + quoted(d));
  expect_one_line_error(r, 2, "folder '" + d.string() + "' is not writable");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(tree_hash(d), before);
  fs::permissions(d, fs::perms::owner_all, fs::perm_options::add);
}

// A genome that `flappy play` takes.
fs::path genome(const fs::path& root) {
  GenomeFile g;
  g.shape = MlpShape({3, 2, 1});
  g.genome = Genome::Zero(g.shape.num_params());
  save_genome(root / "g.genome", g);
  return root / "g.genome";
}

TEST(Outputs, PlayVideoRefusesAnExistingFileAndAnotherContainer) {
  Scratch s;
  const std::string play = "flappy play --max-frames 5 --genome " + quoted(genome(s.path));
  write(s.path / "game.avi", "my video");
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli(play + " --video " + quoted(s.path / "game.avi")), 2,
                        "--video '" + (s.path / "game.avi").string() + "' already exists; anv1 never overwrites");
  // The recorder writes MJPG in .avi only: another name would get a codec's warning, or no file.
  expect_one_line_error(run_cli(play + " --video " + quoted(s.path / "game.mp4")), 2, "--video must name a .avi file");
  expect_one_line_error(run_cli(play + " --video " + quoted(s.path / "game")), 2, "--video must name a .avi file");
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(Outputs, PlayFramesRefusesAFolderThatHoldsFiles) {
  Scratch s;
  const std::string play = "flappy play --max-frames 5 --genome " + quoted(genome(s.path));
  fs::create_directories(s.path / "frames");
  write(s.path / "frames" / "frame_000003.png", "my frame");
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli(play + " --frames " + quoted(s.path / "frames")), 2, "already exists");
  EXPECT_EQ(tree_hash(s.path), before);
}

}  // namespace
}  // namespace anv1::robustness
