// LocNet evaluation: labels.csv parsing, tallies, the confusion matrix as text and image, a folder run.
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "anv1/locnet/eval.hpp"

namespace fs = std::filesystem;
using namespace anv1;
using namespace anv1::locnet;

namespace {
const fs::path kSource = ANV1_SOURCE_DIR;
const fs::path kData = kSource / "tests" / "data" / "locnet";

struct TempDir : anv1::test::TempDir {
  TempDir() : anv1::test::TempDir("anv1-loceval") {}
};
void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }
}  // namespace

TEST(LocNetLabels, ReadsTheDatasetHeaderLayout) {
  TempDir t;
  write_text(t.path / "labels.csv", "file,class_id,class_name,u,v\na.png,0,top-left,0.1,0.1\nb.png,9,none,-1,-1\n");
  auto items = read_labels(t.path);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].file, t.path / "a.png");
  EXPECT_EQ(items[0].label, Cell::TopLeft);
  EXPECT_EQ(items[1].label, Cell::None);
}

TEST(LocNetLabels, ReadsHeaderlessAndReorderedColumns) {
  TempDir t;
  write_text(t.path / "labels.csv", "a.png,4\r\nb.png,5\r\n\n");
  auto items = read_labels(t.path);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].label, Cell::Right);
  write_text(t.path / "labels.csv", "u,v,class,file\n0.5,0.5,4,c.png\n");
  items = read_labels(t.path);
  ASSERT_EQ(items.size(), 1u);
  EXPECT_EQ(items[0].file, t.path / "c.png");
  EXPECT_EQ(items[0].label, Cell::Center);
}

TEST(LocNetLabels, BadRowsNameTheLine) {
  TempDir t;
  EXPECT_THROW(read_labels(t.path), LabelsError);
  auto msg = [&](const std::string& text) {
    write_text(t.path / "labels.csv", text);
    try {
      read_labels(t.path);
    } catch (const LabelsError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg("file,class_id\na.png,10\n").find("line 2"), std::string::npos);
  EXPECT_NE(msg("file,class_id\na.png,1\nb.png,x\n").find("line 3"), std::string::npos);
  EXPECT_NE(msg("file,class_id,class_name\na.png,1,center\n").find("disagrees"), std::string::npos);
  EXPECT_NE(msg("name,u\na,1\n").find("header"), std::string::npos);
  EXPECT_NE(msg("file,class_id\na.png\n").find("too few"), std::string::npos);
  EXPECT_NE(msg("").find("empty"), std::string::npos);
}

TEST(LocNetTally, CountsConfusionAndRecall) {
  std::vector<Cell> t = {Cell::Left, Cell::Left, Cell::Left, Cell::Right, Cell::None};
  std::vector<Cell> p = {Cell::Left, Cell::Center, Cell::Left, Cell::Right, Cell::Right};
  ClassificationReport e = tally(t, p);
  EXPECT_EQ(e.total, 5);
  EXPECT_EQ(e.correct, 3);
  EXPECT_DOUBLE_EQ(e.accuracy, 0.6);
  EXPECT_EQ(e.confusion[3][4], 1);
  EXPECT_EQ(e.confusion[3][3], 2);
  EXPECT_EQ(e.confusion[9][5], 1);
  EXPECT_DOUBLE_EQ(e.per_class_accuracy[3], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(e.per_class_accuracy[9], 0.0);
  EXPECT_DOUBLE_EQ(e.per_class_accuracy[0], -1.0) << "no support -> -1";
  EXPECT_THROW(tally(t, {}), std::invalid_argument);
}

TEST(LocNetTally, TextTableHasEveryClassAndCount) {
  ClassificationReport e = tally({Cell::TopLeft, Cell::BottomRight, Cell::BottomRight}, {Cell::TopLeft, Cell::None, Cell::BottomRight});
  std::string s = confusion_text(e);
  EXPECT_NE(s.find("accuracy 0.6667 (2/3)"), std::string::npos) << s;
  for (const char* n : kCellNames) EXPECT_NE(s.find(n), std::string::npos) << n;
  // The bottom-right row: 0 ... 0 1 1 with recall 0.5.
  EXPECT_NE(s.find("bottom-right       0     0     0     0     0     0     0     0     1     1   0.5000"),
            std::string::npos)
      << s;
}

TEST(LocNetEvaluate, FolderRunScoresTheRecordedClasses) {
  // The reference images labelled with onnxruntime's classes: accuracy 1; relabel one: 1 - 1/n.
  std::ifstream in(kData / "reference.json");
  auto ref = nlohmann::json::parse(in);
  TempDir t;
  std::ofstream csv(t.path / "labels.csv");
  csv << "file,class_id,class_name,u,v\n";
  int n = 0;
  for (const auto& c : ref["cases"]) {
    fs::copy_file(kData / c["file"].get<std::string>(), t.path / c["file"].get<std::string>());
    int cls = c["class"].get<int>();
    if (n == 0) cls = (cls + 1) % kNumCells;
    csv << c["file"].get<std::string>() << "," << cls << "," << cell_name(cls) << ",0,0\n";
    ++n;
  }
  csv.close();
  LocNet net(LocNetConfig{kSource / "models" / "locnet.json", 1, true});
  for (int batch : {1, 4, 64}) {
    ClassificationReport e = evaluate(net, read_labels(t.path), batch);
    EXPECT_EQ(e.total, n);
    EXPECT_EQ(e.correct, n - 1) << "batch " << batch;
  }
  EXPECT_THROW(evaluate(net, read_labels(t.path), 0), std::invalid_argument);
  fs::remove(t.path / ref["cases"][2]["file"].get<std::string>());
  EXPECT_THROW(evaluate(net, read_labels(t.path), 4), ImageError);
}
