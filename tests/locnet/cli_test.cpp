// `anv1 locnet classify | eval`: JSON keys, agreement with the library, exit codes for bad input.
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "anv1/imageio.hpp"
#include "anv1/locnet/locnet.hpp"

namespace fs = std::filesystem;
using namespace anv1;

namespace {
const fs::path kSource = ANV1_SOURCE_DIR;
const fs::path kBin = fs::path(ANV1_BINARY_DIR) / "apps" / "anv1" / "anv1";
const fs::path kData = kSource / "tests" / "data" / "locnet";

struct Result {
  int code = -1;
  std::string out;
};

// Runs the CLI; stdout captured, stderr to a file so that the one-line error can be checked.
Result run(const std::string& args, std::string* err = nullptr) {
  fs::path errf = fs::temp_directory_path() / ("anv1-locnet-cli-err-" + std::to_string(::getpid()));
  std::string cmd = kBin.string() + " " + args + " 2>" + errf.string();
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (err) {
    std::ifstream in(errf);
    *err = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  fs::remove(errf);
  return r;
}

struct TempDir : anv1::test::TempDir {
  TempDir() : anv1::test::TempDir("anv1-locnet-cli") {}
};
}  // namespace

TEST(LocNetCli, ClassifyJsonHasClassAndTenProbabilitiesPerImage) {
  auto r = run("locnet classify " + (kData / "ref_0.png").string() + " " + (kData / "ref_2x.png").string() + " --json");
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("model"));
  EXPECT_EQ(j["model"]["sha256"].get<std::string>(), locnet::read_card(kSource / "models" / "locnet.json").sha256);
  ASSERT_EQ(j["results"].size(), 2u);
  locnet::LocNet net(locnet::LocNetConfig{kSource / "models" / "locnet.json", 1, true});
  for (const auto& res : j["results"]) {
    for (const char* key : {"file", "class", "class_id", "confidence", "probs", "width", "height", "channels"})
      EXPECT_TRUE(res.contains(key)) << key;
    ASSERT_EQ(res["probs"].size(), static_cast<std::size_t>(kNumCells));
    auto p = net.classify(anv1::read_image(res["file"].get<std::string>()));
    EXPECT_EQ(res["class_id"].get<int>(), static_cast<int>(p.cell));
    EXPECT_EQ(res["class"].get<std::string>(), cell_name(static_cast<int>(p.cell)));
    for (int k = 0; k < kNumCells; ++k)
      EXPECT_NEAR(res["probs"][kCellNames[static_cast<std::size_t>(k)]].get<double>(), p.probs[static_cast<std::size_t>(k)], 1e-6);
  }
  EXPECT_EQ(j["results"][1]["width"].get<int>(), 128);
}

// The result is one JSON line on stdout (as without --json, the old flag kept hidden); the text for a
// person, a line per image, goes to stderr; --quiet prints nothing.
TEST(LocNetCli, ClassifyPrintsOneJsonLineAndATextLinePerImageOnStderr) {
  const std::string images = (kData / "ref_0.png").string() + " " + (kData / "ref_gray.png").string();
  std::string err;
  auto r = run("locnet classify " + images, &err);
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  EXPECT_EQ(nlohmann::json::parse(r.out)["results"].size(), 2u);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2);
  EXPECT_NE(err.find("ref_gray.png\t"), std::string::npos);
  EXPECT_EQ(run("locnet classify " + images + " --quiet").out, "");
}

TEST(LocNetCli, EvalJsonHasAccuracyConfusionAndWritesThePng) {
  TempDir t;
  std::ifstream in(kData / "reference.json");
  auto ref = nlohmann::json::parse(in);
  std::ofstream csv(t.path / "labels.csv");
  csv << "file,class_id,class_name,u,v\n";
  for (const auto& c : ref["cases"]) {
    fs::copy_file(kData / c["file"].get<std::string>(), t.path / c["file"].get<std::string>());
    csv << c["file"].get<std::string>() << "," << c["class"].get<int>() << "," << cell_name(c["class"].get<int>())
        << ",0.5,0.5\n";
  }
  csv.close();
  auto r = run("locnet eval " + t.path.string() + " --json --batch 4 --png " + (t.path / "cm.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"accuracy", "correct", "total", "per_class_accuracy", "support", "confusion", "classes",
                          "confusion_png", "model"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), 1.0);
  EXPECT_EQ(j["total"].get<long>(), static_cast<long>(ref["cases"].size()));
  EXPECT_EQ(j["confusion"].size(), 10u);
  EXPECT_TRUE(fs::is_regular_file(t.path / "cm.png"));
  Image png = anv1::read_image(t.path / "cm.png");
  EXPECT_GT(png.width, 500);
  // The table for a person goes to stderr.
  std::string err;
  auto text = run("locnet eval " + t.path.string() + " --png " + (t.path / "cm2.png").string(), &err);
  ASSERT_EQ(text.code, 0);
  EXPECT_NE(err.find("accuracy 1.0000"), std::string::npos) << err;
  EXPECT_NE(err.find("bottom-right"), std::string::npos);
}

TEST(LocNetCli, BadInputIsExit2WithOneLineOnStderr) {
  TempDir t;
  std::string err;
  EXPECT_EQ(run("locnet classify " + (t.path / "missing.png").string(), &err).code, 2);
  std::ofstream(t.path / "bad.png") << "not a png";
  EXPECT_EQ(run("locnet classify " + (t.path / "bad.png").string(), &err).code, 2);
  EXPECT_NE(err.find("cannot be decoded"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(run("locnet eval " + t.path.string(), &err).code, 2) << "no labels.csv";
  EXPECT_NE(err.find("labels.csv"), std::string::npos) << err;
  EXPECT_EQ(run("locnet classify " + (kData / "ref_0.png").string() + " --model " + (t.path / "none.json").string(), &err)
                .code,
            2);
  EXPECT_EQ(run("locnet classify " + (kData / "ref_0.png").string() + " --threads -3", &err).code, 2);
  EXPECT_EQ(run("locnet", &err).code, 2) << "a subcommand is required";
  // A labels.csv naming a missing image: refused before the model runs or anything is written.
  std::ofstream(t.path / "labels.csv") << "file,class_id\nnothere.png,3\n";
  EXPECT_EQ(run("locnet eval " + t.path.string() + " --json", &err).code, 2);
  EXPECT_FALSE(fs::exists(t.path / "locnet_confusion.png"));
}

// Out-of-range values are refused under the user's flag, by the one check of each (LocNetConfig for
// --threads, the command for --batch), before any image is read; --help states the same ranges.
TEST(LocNetCli, OutOfRangeValuesNameTheFlag) {
  TempDir t;
  const std::string image = (kData / "ref_0.png").string();
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"--threads 300", "--threads must be in 0..256, got 300"},
           {"--threads -3", "--threads must be >= 0, got -3"},
           {"--batch 0", "--batch must be in 1..4096, got 0"},
           {"--batch 4097", "--batch must be in 1..4096, got 4097"}}) {
    std::string err;
    EXPECT_EQ(run("locnet classify " + image + " " + args, &err).code, 2) << args;
    EXPECT_EQ(err, "anv1: error: " + message + "\n") << args;
    EXPECT_EQ(run("locnet eval " + t.path.string() + " " + args, &err).code, 2) << args;
    EXPECT_EQ(err, "anv1: error: " + message + "\n") << args;
  }
  const std::string help = run("locnet classify --help").out;
  EXPECT_NE(help.find("must be in 0..256"), std::string::npos) << help;
  EXPECT_NE(help.find("must be in 1..4096"), std::string::npos) << help;
}

TEST(LocNetCli, DamagedModelIsExit1) {
  TempDir t;
  auto card = nlohmann::json::parse(std::ifstream(kSource / "models" / "locnet.json"));
  card["model"] = "locnet.onnx";
  std::ofstream(t.path / "locnet.json") << card.dump();
  std::ofstream(t.path / "locnet.onnx") << "truncated";
  std::string err;
  EXPECT_EQ(run("locnet classify " + (kData / "ref_0.png").string() + " --model " + (t.path / "locnet.json").string(), &err)
                .code,
            1);
  EXPECT_NE(err.find("sha256"), std::string::npos) << err;
}

TEST(LocNetCli, HelpOnEverySubcommand) {
  for (const char* sub : {"locnet --help", "locnet classify --help", "locnet eval --help"}) {
    auto r = run(sub);
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}
