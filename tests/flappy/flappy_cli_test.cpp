// `anv1 flappy ...` end to end: outputs, resume, and bad input (one line on stderr, exit 2, nothing
// written over).
#include <gtest/gtest.h>
#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "anv1/evolve/genome_io.hpp"

namespace anv1 {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out, err;
};

// Runs the CLI with `args`, capturing stdout and stderr.
Result run(const std::string& args) {
  const fs::path dir = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "flappy_cli";
  fs::create_directories(dir);
  // ctest runs these tests as parallel processes: every call gets its own capture files.
  static int calls = 0;
  const std::string tag = std::to_string(::getpid()) + "_" + std::to_string(++calls);
  const std::string o = (dir / ("stdout_" + tag + ".txt")).string(), e = (dir / ("stderr_" + tag + ".txt")).string();
  const std::string cmd = std::string("'") + ANV1_CLI + "' " + args + " >'" + o + "' 2>'" + e + "' </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(o);
  r.err = read_file(e);
  fs::remove(o);
  fs::remove(e);
  return r;
}

fs::path scratch(const std::string& name) {
  fs::path p = fs::path(ANV1_BINARY_DIR) / "test_scratch" / "flappy_cli" / name;
  fs::remove_all(p);
  return p;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

void expect_usage_error(const Result& r, const std::string& words) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
}

nlohmann::json json_file(const fs::path& p) { return nlohmann::json::parse(read_file(p)); }

// generations.csv without the wall-clock column.
std::string csv_without_seconds(const fs::path& p) {
  std::istringstream in(read_file(p));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

TEST(FlappyCli, EverySubcommandHasHelp) {
  for (const char* sub : {"flappy train", "flappy play", "flappy compare"}) {
    Result r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--"), std::string::npos) << sub;
  }
}

TEST(FlappyCli, BadOptionsAreOneLineExitTwoAndWriteNothing) {
  const fs::path out = scratch("bad");
  expect_usage_error(run("flappy train --algo neat --out '" + out.string() + "'"), "--algo");
  expect_usage_error(run("flappy train --pop 0 --out '" + out.string() + "'"), "--pop");
  expect_usage_error(run("flappy train --hidden -3 --out '" + out.string() + "'"), "--hidden");
  expect_usage_error(run("flappy train --max-frames 0 --out '" + out.string() + "'"), "--max-frames");
  expect_usage_error(run("flappy compare --seeds 0 --out '" + out.string() + "'"), "--seeds");
  expect_usage_error(run("flappy compare --generations -1 --out '" + out.string() + "'"), "--generations");
  EXPECT_FALSE(fs::exists(out));
}

// stderr of a run, without the trailing newline.
std::string error_line(const Result& r) {
  std::string e = r.err;
  while (!e.empty() && e.back() == '\n') e.pop_back();
  return e;
}

// Exit 2, exactly one line "anv1: error: <message>" on stderr, and `out` not created.
void expect_refused(const std::string& args, const fs::path& out, const std::string& message) {
  const Result r = run(args + " --out '" + out.string() + "'");
  EXPECT_EQ(r.code, 2) << args << ": " << r.err;
  EXPECT_EQ(lines(r.err), 1) << args << ": " << r.err;
  EXPECT_EQ(error_line(r), "anv1: error: " + message) << args;
  EXPECT_FALSE(fs::exists(out)) << args;
}

// A value out of range is refused by the one check of the library config it lands in, under the user's
// flag: "--pop must be in 2..1000000, got 1" (not "Anv1Config.population ..."), and nothing is written.
TEST(FlappyCli, OutOfRangeValuesNameTheFlagAndWriteNothing) {
  const fs::path out = scratch("flag_named");
  const std::string train = "flappy train ";
  expect_refused(train + "--pop 1", out, "--pop must be in 2..1000000, got 1");
  expect_refused(train + "--algo batchu --pop 1", out, "--pop must be in 2..1000000, got 1");
  expect_refused(train + "--pop 1000001", out, "--pop must be in 2..1000000, got 1000001");
  expect_refused(train + "--hidden -3", out, "--hidden must be in 1..65536, got -3");
  expect_refused(train + "--hidden 65537", out, "--hidden must be in 1..65536, got 65537");
  expect_refused(train + "--generations 0", out, "--generations must be >= 1, got 0");
  expect_refused(train + "--max-frames 0", out, "--max-frames must be in 1..100000000, got 0");
  expect_refused(train + "--mutation-magnitude -1", out, "--mutation-magnitude must be in [0, 1000000], got -1");
  expect_refused(train + "--init-scale 0", out, "--init-scale must be in (0, 1000000], got 0");
  expect_refused(train + "--resistance-floor 0.99", out, "--resistance-floor must be in [0, 0.95], got 0.99");
  // The anv1 settings are recorded in config.json whatever the algorithm, so they are checked too.
  expect_refused(train + "--algo batchu --init-scale -2", out, "--init-scale must be in (0, 1000000], got -2");
  expect_refused(train + "--threads -1", out, "--threads must be >= 0, got -1");
  expect_refused(train + "--threads 5000", out, "--threads must be in 1..1024, got 5000");

  const std::string compare = "flappy compare ";
  expect_refused(compare + "--seeds 0", out, "--seeds must be in 1..1000, got 0");
  expect_refused(compare + "--pop 1", out, "--pop must be in 2..1000000, got 1");
  expect_refused(compare + "--generations 0", out, "--generations must be >= 1, got 0");
  expect_refused(compare + "--max-frames 0", out, "--max-frames must be in 1..100000000, got 0");
  expect_refused(compare + "--anv1-mutation-magnitude -1", out, "--anv1-mutation-magnitude must be in [0, 1000000], got -1");
  expect_refused(compare + "--anv1-init-scale 0", out, "--anv1-init-scale must be in (0, 1000000], got 0");
  expect_refused(compare + "--anv1-resistance-floor 1", out, "--anv1-resistance-floor must be in [0, 0.95], got 1");

  // play writes a video or frames: refused before either.
  const fs::path dir = scratch("flag_named_play");
  fs::create_directories(dir);
  GenomeFile g;
  g.shape = MlpShape({3, 2, 1});
  g.genome = Genome::Zero(g.shape.num_params());
  save_genome(dir / "g.genome", g);
  const std::string play = "flappy play --genome '" + (dir / "g.genome").string() + "' ";
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--scale 9", "--scale must be in 1..8, got 9"},
           {"--generation -1", "--generation must be >= 0, got -1"},
           {"--max-frames 0", "--max-frames must be in 1..100000000, got 0"}}) {
    const Result r = run(play + args + " --video '" + (dir / "x.avi").string() + "'");
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_EQ(error_line(r), "anv1: error: " + message) << args;
    EXPECT_FALSE(fs::exists(dir / "x.avi")) << args;
  }
  const Result both = run(play + "--video '" + (dir / "x.avi").string() + "' --frames '" + (dir / "f").string() + "'");
  EXPECT_EQ(both.code, 2);
  EXPECT_EQ(error_line(both), "anv1: error: give --video FILE or --frames DIR, not both");
  EXPECT_FALSE(fs::exists(dir / "x.avi"));
  EXPECT_FALSE(fs::exists(dir / "f"));
}

// A name outside an enum's table fails the parse: exit 2, one line naming the flag and the names.
TEST(FlappyCli, UnknownNamesAreRefusedWithTheNamesThatExist) {
  const fs::path out = scratch("bad_enum");
  expect_refused("flappy train --algo neat", out, "--algo must be one of anv1, anv2, batchu, got 'neat'");
  expect_refused("flappy train --crossover swapped", out, "--crossover must be one of intended, aliased, got 'swapped'");
  expect_refused("flappy compare --baseline-crossover 1", out,
                 "--baseline-crossover must be one of intended, aliased, got '1'");  // not the enum's integer
  expect_refused("reproduce --perception sonar", out, "--perception must be one of locnet, oracle, got 'sonar'");
}

// --help states the range the check enforces: the requirement of each refusal above.
TEST(FlappyCli, HelpStatesTheRangesTheChecksEnforce) {
  struct Case {
    const char* command;
    const char* bad;
  };
  const fs::path out = scratch("help_ranges");
  for (const Case& c : {Case{"flappy train", "--pop 1"}, Case{"flappy train", "--hidden -1"}, Case{"flappy train", "--generations 0"},
                        Case{"flappy train", "--max-frames 0"}, Case{"flappy train", "--init-scale 0"},
                        Case{"flappy train", "--mutation-magnitude -1"}, Case{"flappy train", "--resistance-floor 1"},
                        Case{"flappy compare", "--seeds 0"}, Case{"flappy compare", "--pop 1"},
                        Case{"flappy compare", "--anv1-init-scale 0"}, Case{"flappy play", "--scale 0"},
                        Case{"reproduce", "--seeds 0"}, Case{"reproduce", "--generations 0"}}) {
    const std::string command = c.command;
    const std::string rest = command == "flappy play" ? " --genome x" : " --out '" + out.string() + "'";
    const Result r = run(command + " " + c.bad + rest);
    ASSERT_EQ(r.code, 2) << c.command << " " << c.bad;
    const std::string flag = std::string(c.bad).substr(0, std::string(c.bad).find(' '));
    const std::size_t must = r.err.find(" must be "), got = r.err.rfind(", got ");
    ASSERT_NE(must, std::string::npos) << r.err;
    ASSERT_NE(got, std::string::npos) << r.err;
    ASSERT_EQ(r.err.find("anv1: error: " + flag + " must be "), 0u) << r.err;
    const std::string requirement = r.err.substr(must + 1, got - must - 1);  // "must be in 2..1000000"
    const std::string help = run(std::string(c.command) + " --help").out;
    const std::size_t line = help.find("  " + flag + " ");
    ASSERT_NE(line, std::string::npos) << flag;
    const std::size_t next = help.find("\n  -", line + 1);
    EXPECT_NE(help.substr(line, next - line).find(requirement), std::string::npos)
        << c.command << " --help of " << flag << " lacks '" << requirement << "':\n" << help.substr(line, next - line);
  }
  EXPECT_FALSE(fs::exists(out));
}

// reproduce checks both experiments' settings before it writes its folder or runs anything.
TEST(FlappyCli, ReproduceChecksEverySettingBeforeWriting) {
  const fs::path out = scratch("reproduce_bad");
  expect_refused("reproduce --seeds 0", out, "--seeds must be in 1..1000, got 0");
  expect_refused("reproduce --skip-flappy --seeds 1001", out, "--seeds must be in 1..1000, got 1001");
  expect_refused("reproduce --generations 0", out, "--generations must be >= 1, got 0");
  expect_refused("reproduce --center-seeds 0", out, "--center-seeds must be >= 1, got 0");
  expect_refused("reproduce --threads 5000 --skip-flappy", out, "--threads must be in 1..1024, got 5000");
}

TEST(FlappyCli, TrainWritesTheRunFolderAndResumesToTheSameNumbers) {
  const fs::path a = scratch("train_a"), b = scratch("train_b");
  const std::string common = "flappy train --algo anv1 --pop 12 --seed 3 --max-frames 400 --threads 2";
  Result r = run(common + " --generations 4 --out '" + a.string() + "' --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"config.json", "generations.csv", "checkpoint.bin", "champion.genome", "summary.json", "learning_curve.png"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  const std::string header = read_file(a / "generations.csv").substr(0, read_file(a / "generations.csv").find('\n'));
  EXPECT_EQ(header, "generation,best,normalized_score,min,best_pipes,mean_pipes,frames,bird_frames,mutation_resistance,seconds");
  nlohmann::json s = json_file(a / "summary.json");
  EXPECT_EQ(s["generations"], 4);
  EXPECT_EQ(s["network"], "3-50-1 sigmoid/sigmoid");  // the paper's hidden layer for ANv1
  // config.json: every resolved value (enums by name, the paper's hidden size), plus "version".
  const nlohmann::json config = json_file(a / "config.json");
  std::vector<std::string> keys;
  for (const auto& item : config.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"adaptive_magnitude", "algo", "anv2_change_immigrants", "anv2_elite",
                                            "anv2_immigrants", "anv2_stagnation", "anv2_without", "command",
                                            "crossover", "game", "generations", "hidden", "history", "init_scale",
                                            "magnitude_max", "magnitude_min", "max_frames", "memory_init",
                                            "mutation_magnitude", "network", "policy", "pop", "resistance_floor",
                                            "seed", "version"}));
  EXPECT_EQ(config["algo"], "anv1");
  EXPECT_EQ(config["crossover"], "aliased");
  EXPECT_EQ(config["hidden"], 50);
  EXPECT_EQ(config["pop"], 12);
  EXPECT_EQ(config["seed"], 3);
  EXPECT_EQ(config["max_frames"], 400);
  EXPECT_EQ(config["init_scale"], 30.0);
  EXPECT_EQ(config["mutation_magnitude"], 3.0);

  // Stopped at 2 then resumed to 4 gives the uninterrupted run's numbers.
  ASSERT_EQ(run(common + " --generations 2 --out '" + b.string() + "' --quiet").code, 0);
  Result res = run("flappy train --resume '" + b.string() + "' --generations 4 --quiet");
  ASSERT_EQ(res.code, 0) << res.err;
  EXPECT_EQ(csv_without_seconds(a / "generations.csv"), csv_without_seconds(b / "generations.csv"));
  EXPECT_EQ(read_file(a / "champion.genome"), read_file(b / "champion.genome"));

  // A second run into the same folder is refused and changes nothing.
  const std::string before = read_file(a / "generations.csv");
  expect_usage_error(run(common + " --generations 2 --out '" + a.string() + "'"), "already holds a run");
  EXPECT_EQ(read_file(a / "generations.csv"), before);

  // batchu gets the paper's 3-7-1.
  const fs::path c = scratch("train_c");
  ASSERT_EQ(run("flappy train --algo batchu --pop 10 --generations 2 --max-frames 300 --quiet --out '" + c.string() + "'").code, 0);
  EXPECT_EQ(json_file(c / "summary.json")["network"], "3-7-1 sigmoid/sigmoid");
}

// The enums a run was started with come back from config.json on --resume: a baseline run with the
// intended crossover resumed is the uninterrupted run, not one with the default (aliased) crossover.
TEST(FlappyCli, ResumeReadsTheEnumsBackFromConfigJson) {
  const fs::path a = scratch("resume_enum_a"), b = scratch("resume_enum_b");
  const std::string common = "flappy train --algo batchu --crossover intended --pop 10 --seed 5 --max-frames 300 --quiet";
  ASSERT_EQ(run(common + " --generations 4 --out '" + a.string() + "'").code, 0);
  ASSERT_EQ(run(common + " --generations 2 --out '" + b.string() + "'").code, 0);
  EXPECT_EQ(json_file(b / "config.json")["crossover"], "intended");
  EXPECT_EQ(json_file(b / "config.json")["algo"], "batchu");
  const Result r = run("flappy train --resume '" + b.string() + "' --generations 4 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(csv_without_seconds(a / "generations.csv"), csv_without_seconds(b / "generations.csv"));
  EXPECT_EQ(read_file(a / "champion.genome"), read_file(b / "champion.genome"));
  EXPECT_EQ(json_file(b / "summary.json")["algorithm"], "batchu");
}

// A config.json holding a name this build does not know is refused, not read as the enum's first value.
TEST(FlappyCli, ResumeRefusesAConfigJsonItCannotReadBack) {
  const fs::path dir = scratch("resume_bad_config");
  ASSERT_EQ(run("flappy train --pop 6 --generations 1 --max-frames 100 --quiet --out '" + dir.string() + "'").code, 0);
  nlohmann::json config = json_file(dir / "config.json");
  config["crossover"] = "swapped";
  std::ofstream(dir / "config.json") << config.dump(2);
  const std::string before = read_file(dir / "generations.csv");
  expect_usage_error(run("flappy train --resume '" + dir.string() + "' --generations 2"), "crossover");
  config["crossover"] = "aliased";
  config.erase("pop");
  std::ofstream(dir / "config.json") << config.dump(2);
  expect_usage_error(run("flappy train --resume '" + dir.string() + "' --generations 2"), "incomplete");
  EXPECT_EQ(read_file(dir / "generations.csv"), before);
}

TEST(FlappyCli, PlayReplaysAGenomeAndRendersIt) {
  const fs::path dir = scratch("play");
  fs::create_directories(dir);
  // A 3-2-1 genome that flaps when the bird is 12 px below the gap centre: plays reasonably.
  GenomeFile g;
  g.shape = MlpShape({3, 2, 1});
  g.genome = Genome::Zero(g.shape.num_params());
  g.genome[0] = 512;       // W0(0, y)
  g.genome[4] = -512;      // W0(0, gap)
  g.genome[6] = -12;       // b0(0)
  g.genome[8] = -40;       // W1(0, 0)
  g.genome[10] = 20;       // b1
  save_genome(dir / "good.genome", g);
  Result r = run("flappy play --genome '" + (dir / "good.genome").string() + "' --seed 4 --max-frames 400 --frames '" +
                 (dir / "frames").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["pipes"].get<int>(), 1);
  EXPECT_EQ(j["fitness"].get<double>(), j["frames"].get<int>() + 25.0 * j["pipes"].get<int>());
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
  // One frame before the first step and one after each: frames credited + 1 (+ 1 more after a ceiling death).
  const int rendered = j["rendered_frames"].get<int>();
  EXPECT_GE(rendered, j["frames"].get<int>() + 1);
  EXPECT_LE(rendered, j["frames"].get<int>() + 2);
  int pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, rendered);
  Result v = run("flappy play --genome '" + (dir / "good.genome").string() + "' --max-frames 60 --video '" +
                 (dir / "game.avi").string() + "'");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_GT(fs::file_size(dir / "game.avi"), 1000u);
  // An existing video is not written over.
  const auto size = fs::file_size(dir / "game.avi");
  expect_usage_error(run("flappy play --genome '" + (dir / "good.genome").string() + "' --video '" +
                         (dir / "game.avi").string() + "'"),
                     "already exists");
  EXPECT_EQ(fs::file_size(dir / "game.avi"), size);
}

TEST(FlappyCli, PlayRejectsGenomesOfTheWrongShapeOrKind) {
  const fs::path dir = scratch("play_bad");
  fs::create_directories(dir);
  GenomeFile g;
  g.shape = MlpShape({4, 7, 1});
  g.genome = Genome::Zero(g.shape.num_params());
  save_genome(dir / "four_inputs.genome", g);
  expect_usage_error(run("flappy play --genome '" + (dir / "four_inputs.genome").string() + "' --video '" +
                         (dir / "x.avi").string() + "'"),
                     "3 inputs and 1 output");
  EXPECT_FALSE(fs::exists(dir / "x.avi"));
  std::ofstream(dir / "junk.genome") << "not a genome";
  expect_usage_error(run("flappy play --genome '" + (dir / "junk.genome").string() + "'"), "junk.genome");
  expect_usage_error(run("flappy play --genome '" + (dir / "missing.genome").string() + "'"), "missing.genome");
}

TEST(FlappyCli, CompareWritesPerSeedCsvsAChartAndTheRatio) {
  const fs::path out = scratch("compare");
  Result r = run("flappy compare --seeds 2 --generations 3 --pop 8 --max-frames 300 --threads 2 --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"anv1_seed1.csv", "anv1_seed2.csv", "batchu_seed1.csv", "batchu_seed2.csv", "compare.png",
                        "summary.json", "config.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  nlohmann::json s = json_file(out / "summary.json");
  ASSERT_EQ(s["per_seed"].size(), 2u);
  std::vector<double> ratios;
  for (const auto& p : s["per_seed"]) {
    ratios.push_back(p["ratio"].get<double>());
    EXPECT_DOUBLE_EQ(p["ratio"].get<double>(),
                     p["anv1_final_normalized_score"].get<double>() / p["batchu_final_normalized_score"].get<double>());
  }
  EXPECT_DOUBLE_EQ(s["ratio"].get<double>(), (ratios[0] + ratios[1]) / 2);  // the median of two
  // Bootstrap medians of two values are r0, r1 or their mean, a quarter of the time each extreme: the
  // 5th and 95th percentiles are the two values themselves.
  ASSERT_EQ(s["ratio_bootstrap_5_95"].size(), 2u);
  EXPECT_DOUBLE_EQ(s["ratio_bootstrap_5_95"][0].get<double>(), std::min(ratios[0], ratios[1]));
  EXPECT_DOUBLE_EQ(s["ratio_bootstrap_5_95"][1].get<double>(), std::max(ratios[0], ratios[1]));
  // The per-seed CSV's last normalized score is the summary's.
  std::istringstream csv(read_file(out / "anv1_seed2.csv"));
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  const double final_score = std::stod(last.substr(last.find(',', last.find(',') + 1) + 1));
  EXPECT_DOUBLE_EQ(final_score, s["per_seed"][1]["anv1_final_normalized_score"].get<double>());
  // A second comparison into the same folder is refused.
  expect_usage_error(run("flappy compare --seeds 1 --generations 1 --out '" + out.string() + "'"), "already holds");
}

// A generations CSV's column `name`, one value per generation.
std::vector<double> csv_column(const fs::path& csv_path, const std::string& name) {
  std::istringstream csv(read_file(csv_path));
  std::string line, cell;
  std::getline(csv, line);
  std::istringstream header(line);
  int index = 0;
  while (std::getline(header, cell, ',') && cell != name) ++index;
  EXPECT_EQ(cell, name) << csv_path;
  std::vector<double> v;
  while (std::getline(csv, line)) {
    std::istringstream row(line);
    for (int i = 0; i <= index; ++i) std::getline(row, cell, ',');
    v.push_back(std::stod(cell));
  }
  return v;
}

// summary.json's "learning" is what the runs' CSVs say: per algorithm and threshold, the seeds whose best
// bird ever passed that many pipes, the first generation it did (or null), the share at the last
// generation, and the median of the last generation's best pipes. ANv1's seed 8 passes 50 pipes within
// 25 generations (generation 22 today) and neither run passes 200, so both a generation and a null are checked.
TEST(FlappyCli, CompareReportsHowOftenRunsLearnedFromTheirBestPipes) {
  const fs::path out = scratch("compare_learning");
  Result r = run("flappy compare --seeds 2 --first-seed 7 --generations 25 --threads 2 --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json learning = json_file(out / "summary.json")["learning"];
  EXPECT_EQ(learning["seeds"], nlohmann::json::parse("[7, 8]"));
  EXPECT_TRUE(learning["definition"].is_string());
  bool some_generation = false, some_null = false;
  for (const char* algo : {"anv1", "batchu"}) {
    const nlohmann::json& a = learning[algo];
    std::vector<double> last;
    for (const char* t : {"50", "200"}) {
      const double threshold = std::stod(t);
      int ever = 0, at_last = 0;
      ASSERT_EQ(a["generations_to_capable"][t].size(), 2u) << algo << " " << t;
      for (int s = 0; s < 2; ++s) {
        const std::vector<double> best =
            csv_column(out / (std::string(algo) + "_seed" + std::to_string(7 + s) + ".csv"), "best_pipes");
        ASSERT_EQ(best.size(), 25u);
        const auto first = std::find_if(best.begin(), best.end(), [&](double p) { return p >= threshold; });
        const nlohmann::json& g = a["generations_to_capable"][t][s];
        if (first == best.end()) {
          EXPECT_TRUE(g.is_null()) << algo << " seed " << 7 + s << " " << t;
          some_null = true;
        } else {
          EXPECT_EQ(g, first - best.begin()) << algo << " seed " << 7 + s << " " << t;
          some_generation = true;
        }
        ever += first != best.end();
        at_last += best.back() >= threshold;
        if (t[0] == '5') last.push_back(best.back());
      }
      EXPECT_DOUBLE_EQ(a["capable_fraction"][t].get<double>(), ever / 2.0) << algo << " " << t;
      EXPECT_DOUBLE_EQ(a["capable_at_last_generation"][t].get<double>(), at_last / 2.0) << algo << " " << t;
    }
    EXPECT_DOUBLE_EQ(a["final_best_pipes_median"].get<double>(), (last[0] + last[1]) / 2);  // the median of two
  }
  EXPECT_TRUE(some_generation);
  EXPECT_TRUE(some_null);
  // The printed line is summary.json's content.
  const nlohmann::json printed = nlohmann::json::parse(r.out);
  EXPECT_EQ(printed["learning"], learning);
  EXPECT_EQ(printed["ratio"], json_file(out / "summary.json")["ratio"]);
}

// The normalized_score column (the third) of a generations CSV; the seconds column is not reproducible.
std::vector<double> score_column(const fs::path& csv_path) {
  std::istringstream csv(read_file(csv_path));
  std::string line;
  std::vector<double> v;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) v.push_back(std::stod(line.substr(line.find(',', line.find(',') + 1) + 1)));
  return v;
}

// compare runs the baseline as the original code is written (the aliased crossover) unless told
// otherwise, records which one in config.json and summary.json, and the choice changes only the baseline.
TEST(FlappyCli, CompareBaselineCrossoverDefaultsToTheOriginalAsWrittenAndIsRecorded) {
  const std::string common = "flappy compare --seeds 1 --generations 6 --pop 12 --max-frames 400 --threads 1 ";
  const fs::path aliased = scratch("compare_aliased"), intended = scratch("compare_intended");
  Result a = run(common + "--out '" + aliased.string() + "'");
  ASSERT_EQ(a.code, 0) << a.err;
  Result i = run(common + "--baseline-crossover intended --out '" + intended.string() + "'");
  ASSERT_EQ(i.code, 0) << i.err;
  EXPECT_EQ(json_file(aliased / "summary.json")["baseline_crossover"], "aliased");
  EXPECT_EQ(json_file(aliased / "config.json")["baseline_crossover"], "aliased");
  EXPECT_EQ(json_file(intended / "summary.json")["baseline_crossover"], "intended");
  EXPECT_EQ(score_column(aliased / "anv1_seed1.csv"), score_column(intended / "anv1_seed1.csv"));
  const auto ba = score_column(aliased / "batchu_seed1.csv"), bi = score_column(intended / "batchu_seed1.csv");
  ASSERT_EQ(ba.size(), 6u);
  EXPECT_EQ(ba[0], bi[0]);  // same initial population
  EXPECT_NE(ba, bi);        // different offspring
  const fs::path bad = scratch("compare_bad");
  expect_usage_error(run("flappy compare --baseline-crossover swapped --out '" + bad.string() + "'"), "--baseline-crossover");
  EXPECT_FALSE(fs::exists(bad / "config.json"));
}

}  // namespace
}  // namespace anv1
