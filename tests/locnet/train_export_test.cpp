// The training script's export path end to end: one short epoch on a tiny folder, then the C++
// LocNet loads the written model + card (sha256 verified) and agrees with the card's classes.
// Needs Debian's python3 with torch (skipped without it); labelled "python".
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "anv1/imageio.hpp"
#include "anv1/locnet/locnet.hpp"
#include "support/temp_dir.hpp"

namespace fs = std::filesystem;
using namespace anv1;

TEST(LocNetTraining, ExportedModelAndCardLoadInCpp) {
  // A real missing dependency, not a failure: the training script needs PyTorch and ONNX.
  if (std::system("/usr/bin/python3 -c 'import torch, onnx' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "skipped: /usr/bin/python3 cannot import torch and onnx (Debian's python3-torch and "
                    "python3-onnx; tools/setup-debian.sh installs them)";
  const fs::path src = ANV1_SOURCE_DIR, data = src / "tests" / "data" / "locnet";
  anv1::test::TempDir scratch("anv1-locnet-train");
  const fs::path& tmp = scratch.path;
  fs::create_directories(tmp / "d");
  auto ref = nlohmann::json::parse(std::ifstream(data / "reference.json"));
  std::ofstream csv(tmp / "d" / "labels.csv");
  csv << "file,class_id,class_name,u,v\n";
  for (int rep = 0; rep < 3; ++rep)
    for (const auto& c : ref["cases"]) {
      if (c["shape"][0].get<int>() != 64 || c["shape"][2].get<int>() != 3) continue;  // network-size RGB only
      std::string f = std::to_string(rep) + "_" + c["file"].get<std::string>();
      fs::copy_file(data / c["file"].get<std::string>(), tmp / "d" / f);
      csv << f << "," << c["class"].get<int>() << "," << cell_name(c["class"].get<int>()) << ",0.5,0.5\n";
    }
  csv.close();
  std::string cmd = "/usr/bin/python3 " + (src / "tools" / "locnet" / "train.py").string() + " --data " +
                    (tmp / "d").string() + " --test-data " + (tmp / "d").string() + " --epochs 1 --batch 8 --out " +
                    (tmp / "out").string() + " > " + (tmp / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << std::ifstream(tmp / "log.txt").rdbuf();
  locnet::LocNet net(locnet::LocNetConfig{tmp / "out" / "locnet.json", 1, true});
  EXPECT_EQ(net.card().width, 64);
  auto card = nlohmann::json::parse(std::ifstream(tmp / "out" / "locnet.json"));
  EXPECT_EQ(card["architecture"]["conv_channels"].size(), 13u) << "VGG16: 13 convolutions";
  for (const auto& op : card["architecture"]["onnx_ops"])
    EXPECT_TRUE(op == "Conv" || op == "Relu" || op == "MaxPool" || op == "Flatten" || op == "Gemm" || op == "Softmax")
        << op;
  EXPECT_EQ(card["training"]["optimizer"], "Adam");
  auto p = net.classify(anv1::read_image(data / "ref_0.png"));
  float sum = 0;
  for (float v : p.probs) sum += v;
  EXPECT_NEAR(sum, 1.f, 1e-5);
}
