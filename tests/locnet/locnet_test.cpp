// LocNet: the shipped model through OpenCV DNN against onnxruntime's recorded outputs, the
// documented input conversions, batching, clones across threads, and every refused input.
#include <gtest/gtest.h>

#include "support/temp_dir.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

#include "anv1/imageio.hpp"
#include "anv1/locnet/eval.hpp"
#include "anv1/locnet/locnet.hpp"

namespace fs = std::filesystem;
using namespace anv1;
using namespace anv1::locnet;

namespace {

const fs::path kSource = ANV1_SOURCE_DIR;
const fs::path kCard = kSource / "models" / "locnet.json";
const fs::path kData = kSource / "tests" / "data" / "locnet";

nlohmann::json reference() {
  std::ifstream in(kData / "reference.json");
  return nlohmann::json::parse(in);
}

std::vector<float> read_f32(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  in.seekg(0, std::ios::end);
  std::vector<float> v(static_cast<std::size_t>(in.tellg()) / sizeof(float));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(float)));
  return v;
}

LocNet shipped() { return LocNet(LocNetConfig{kCard, 1, true}); }

// A scratch folder per test, removed afterwards.
struct TempDir : anv1::test::TempDir {
  TempDir() : anv1::test::TempDir("anv1-locnet") {}
};

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Copies the shipped card and model into `dir`, letting `edit` change the card's JSON first.
fs::path copy_model(const fs::path& dir, const std::function<void(nlohmann::json&)>& edit = nullptr) {
  auto card = nlohmann::json::parse(read_text(kCard));
  fs::copy_file(kCard.parent_path() / card["model"].get<std::string>(), dir / "locnet.onnx");
  card["model"] = "locnet.onnx";
  if (edit) edit(card);
  write_text(dir / "locnet.json", card.dump(2));
  return dir / "locnet.json";
}

template <class F>
std::string model_error_of(F&& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// --- SHA-256 ------------------------------------------------------------------------------------

TEST(Sha256, MatchesFipsTestVectors) {
  EXPECT_EQ(sha256_hex("", 0), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc", 3), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const std::string two_blocks = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";  // 56 bytes
  EXPECT_EQ(sha256_hex(two_blocks.data(), two_blocks.size()),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  const std::string million(1000000, 'a');
  EXPECT_EQ(sha256_hex(million.data(), million.size()),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// --- the shipped model --------------------------------------------------------------------------

TEST(LocNetCard, ShippedCardDescribesTheShippedModel) {
  ModelCard c = read_card(kCard);
  EXPECT_EQ(c.width, 64);
  EXPECT_EQ(c.height, 64);
  EXPECT_EQ(c.channel_order, "RGB");
  for (int i = 0; i < kNumCells; ++i) EXPECT_EQ(c.classes[static_cast<std::size_t>(i)], cell_name(i));
  std::string bytes = read_text(c.model_path);
  EXPECT_EQ(sha256_hex(bytes.data(), bytes.size()), c.sha256);
  EXPECT_LT(bytes.size(), 5u * 1024 * 1024) << "the shipped model should stay a few MB at most";
  for (float s : c.std) EXPECT_GT(s, 0.f);
}

TEST(LocNetReference, RecordedForTheShippedModel) {
  EXPECT_EQ(reference()["model_sha256"].get<std::string>(), read_card(kCard).sha256)
      << "tests/data/locnet was recorded for another model: run .venv/bin/python tools/locnet/record_reference.py";
}

TEST(LocNetReference, EachImageMatchesOnnxruntimeTo1e4) {
  auto ref = reference();
  LocNet net = shipped();
  const double tol = ref["tolerance"].get<double>();
  ASSERT_LE(tol, 1e-4);
  for (const auto& c : ref["cases"]) {
    SCOPED_TRACE(c["file"].get<std::string>());
    Image img = anv1::read_image(kData / c["file"].get<std::string>());
    Prediction p = net.classify(img);
    float sum = 0;
    for (int k = 0; k < kNumCells; ++k) {
      EXPECT_NEAR(p.probs[static_cast<std::size_t>(k)], c["probs"][static_cast<std::size_t>(k)].get<double>(), tol);
      sum += p.probs[static_cast<std::size_t>(k)];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5);
    EXPECT_EQ(static_cast<int>(p.cell), c["class"].get<int>());
    EXPECT_EQ(p.confidence, p.probs[static_cast<std::size_t>(p.cell)]);
  }
}

TEST(LocNetReference, OneBatchedForwardMatchesOnnxruntimeTo1e4) {
  auto ref = reference();
  LocNet net = shipped();
  std::vector<Image> images;
  for (const auto& c : ref["cases"]) images.push_back(anv1::read_image(kData / c["file"].get<std::string>()));
  auto preds = net.classify(images);
  ASSERT_EQ(preds.size(), images.size());
  for (std::size_t i = 0; i < preds.size(); ++i)
    for (int k = 0; k < kNumCells; ++k)
      EXPECT_NEAR(preds[i].probs[static_cast<std::size_t>(k)],
                  ref["cases"][i]["probs"][static_cast<std::size_t>(k)].get<double>(), 1e-4)
          << "image " << i;
}

TEST(LocNetReference, PreprocessingMatchesTheTrainingScriptsFloats) {
  auto ref = reference();
  LocNet net = shipped();
  auto expect = read_f32(kData / ref["preprocess"]["file"].get<std::string>());
  auto got = net.preprocess(anv1::read_image(kData / ref["preprocess"]["image"].get<std::string>()));
  ASSERT_EQ(got.size(), expect.size());
  double worst = 0;
  for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::abs(double(got[i]) - expect[i]));
  EXPECT_LT(worst, 1e-5);
}

TEST(LocNetReference, RawTensorForwardMatchesOnnxruntimeTo1e4) {
  auto ref = reference();
  LocNet net = shipped();
  auto x = read_f32(kData / ref["tensor"]["file"].get<std::string>());
  int batch = ref["tensor"]["batch"].get<int>();
  auto out = net.forward(x, batch);
  ASSERT_EQ(out.size(), static_cast<std::size_t>(batch * kNumCells));
  for (int b = 0; b < batch; ++b)
    for (int k = 0; k < kNumCells; ++k)
      EXPECT_NEAR(out[static_cast<std::size_t>(b * kNumCells + k)],
                  ref["tensor"]["probs"][static_cast<std::size_t>(b)][static_cast<std::size_t>(k)].get<double>(), 1e-4);
  EXPECT_THROW(net.forward(x, batch + 1), std::invalid_argument);
  EXPECT_THROW(net.forward({}, 0), std::invalid_argument);
}

// --- documented conversions -----------------------------------------------------------------------

TEST(LocNetConversion, GrayIsReplicatedToRgb) {
  LocNet net = shipped();
  Image gray(64, 64, 1), rgb(64, 64, 3);
  for (std::size_t i = 0; i < gray.data.size(); ++i) {
    auto v = static_cast<std::uint8_t>((i * 37) % 251);
    gray.data[i] = v;
    for (int c = 0; c < 3; ++c) rgb.data[3 * i + static_cast<std::size_t>(c)] = v;
  }
  EXPECT_EQ(net.preprocess(gray), net.preprocess(rgb));
}

TEST(LocNetConversion, RgbaDropsAlpha) {
  LocNet net = shipped();
  Image rgba(64, 64, 4), rgb(64, 64, 3);
  for (std::size_t i = 0; i < rgb.data.size() / 3; ++i) {
    for (int c = 0; c < 3; ++c) {
      auto v = static_cast<std::uint8_t>((i * 13 + static_cast<std::size_t>(c) * 71) % 256);
      rgb.data[3 * i + static_cast<std::size_t>(c)] = v;
      rgba.data[4 * i + static_cast<std::size_t>(c)] = v;
    }
    rgba.data[4 * i + 3] = static_cast<std::uint8_t>(i % 256);
  }
  EXPECT_EQ(net.preprocess(rgba), net.preprocess(rgb));
}

TEST(LocNetConversion, TwiceTheSizeIsAreaAveragedToTheSameInput) {
  LocNet net = shipped();
  Image small(64, 64, 3), big(128, 128, 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) small.pixel(x, y)[c] = static_cast<std::uint8_t>((x * 5 + y * 11 + c * 50) % 256);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x)
      for (int c = 0; c < 3; ++c) big.pixel(x, y)[c] = small.pixel(x / 2, y / 2)[c];
  EXPECT_EQ(net.preprocess(big), net.preprocess(small));
}

TEST(LocNetConversion, OtherSizesAndAspectRatiosAreResizedNotRefused) {
  LocNet net = shipped();
  for (auto [w, h] : {std::pair{320, 240}, std::pair{17, 9}, std::pair{64, 200}}) {
    Image img(w, h, 3);
    for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
    EXPECT_EQ(net.preprocess(img).size(), 3u * 64 * 64);
    Prediction p = net.classify(img);
    float sum = 0;
    for (float v : p.probs) sum += v;
    EXPECT_NEAR(sum, 1.f, 1e-5);
  }
}

// --- batching, clones, threads --------------------------------------------------------------------

TEST(LocNetBatch, BatchOfMixedImagesEqualsOneByOne) {
  auto ref = reference();
  LocNet net = shipped();
  std::vector<Image> images;
  for (const auto& c : ref["cases"]) images.push_back(anv1::read_image(kData / c["file"].get<std::string>()));
  auto batch = net.classify(images);
  for (std::size_t i = 0; i < images.size(); ++i) {
    auto one = net.classify(images[i]);
    for (int k = 0; k < kNumCells; ++k)
      EXPECT_NEAR(batch[i].probs[static_cast<std::size_t>(k)], one.probs[static_cast<std::size_t>(k)], 1e-6);
    EXPECT_EQ(batch[i].cell, one.cell);
  }
  EXPECT_TRUE(net.classify(std::vector<Image>{}).empty());
}

TEST(LocNetThreads, ConfigSetsOpenCvThreadCount) {
  { LocNet a(LocNetConfig{kCard, 2, true}); }
  EXPECT_EQ(cv::getNumThreads(), 2);
  { LocNet b(LocNetConfig{kCard, 1, true}); }
  EXPECT_EQ(cv::getNumThreads(), 1);
  { LocNet c(LocNetConfig{kCard, 0, true}); }
  EXPECT_EQ(cv::getNumThreads(), 1) << "threads = 0 leaves OpenCV's setting alone";
}

TEST(LocNetThreads, OneClonePerThreadGivesTheSerialResults) {
  auto ref = reference();
  LocNet net = shipped();
  std::vector<Image> images;
  for (const auto& c : ref["cases"]) images.push_back(anv1::read_image(kData / c["file"].get<std::string>()));
  std::vector<Prediction> serial;
  for (const auto& im : images) serial.push_back(net.classify(im));
  constexpr int kThreads = 4;
  std::vector<std::vector<Prediction>> got(kThreads);
  std::vector<LocNet> clones;
  for (int t = 0; t < kThreads; ++t) clones.push_back(net.clone());
  std::vector<std::thread> workers;
  for (int t = 0; t < kThreads; ++t)
    workers.emplace_back([&, t] {
      for (int rep = 0; rep < 5; ++rep)
        for (const auto& im : images) got[static_cast<std::size_t>(t)].push_back(clones[static_cast<std::size_t>(t)].classify(im));
    });
  for (auto& w : workers) w.join();
  for (int t = 0; t < kThreads; ++t)
    for (std::size_t i = 0; i < got[static_cast<std::size_t>(t)].size(); ++i)
      for (int k = 0; k < kNumCells; ++k)
        EXPECT_NEAR(got[static_cast<std::size_t>(t)][i].probs[static_cast<std::size_t>(k)],
                    serial[i % images.size()].probs[static_cast<std::size_t>(k)], 1e-6);
}

// --- refused models -------------------------------------------------------------------------------

TEST(LocNetErrors, ConfigFieldsAreValidated) {
  EXPECT_THROW(LocNet(LocNetConfig{"", 1, true}), std::invalid_argument);
  try {
    LocNet(LocNetConfig{kCard, -1, true});
    FAIL() << "threads -1 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("threads"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("LocNetConfig.threads must be in 0..256, got"), std::string::npos);
  }
  EXPECT_THROW(LocNet(LocNetConfig{kCard, 257, true}), std::invalid_argument);
}

TEST(LocNetErrors, MissingCardOrModelIsAModelError) {
  TempDir t;
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{t.path / "nope.json", 1, true}); }).find("cannot open"),
            std::string::npos);
  auto card = copy_model(t.path);
  fs::remove(t.path / "locnet.onnx");
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{card, 1, true}); }).find("locnet.onnx' cannot open (No such file or directory)"), std::string::npos);
}

TEST(LocNetErrors, TruncatedModelIsRefusedBySha256) {
  TempDir t;
  auto card = copy_model(t.path);
  std::string bytes = read_text(t.path / "locnet.onnx");
  write_text(t.path / "locnet.onnx", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{card, 1, true}); }).find("sha256"), std::string::npos);
}

TEST(LocNetErrors, TruncatedModelIsRefusedByTheParserWithoutSha256) {
  TempDir t;
  auto card = copy_model(t.path);
  std::string bytes = read_text(t.path / "locnet.onnx");
  for (std::size_t keep : {bytes.size() / 2, bytes.size() - 100, std::size_t{10}}) {
    write_text(t.path / "locnet.onnx", bytes.substr(0, keep));
    EXPECT_FALSE(model_error_of([&] { LocNet(LocNetConfig{card, 1, false}); }).empty()) << "kept " << keep;
  }
  write_text(t.path / "locnet.onnx", "this is not an ONNX file");
  EXPECT_FALSE(model_error_of([&] { LocNet(LocNetConfig{card, 1, false}); }).empty());
  write_text(t.path / "locnet.onnx", "");
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{card, 1, false}); }).find("empty"), std::string::npos);
}

TEST(LocNetErrors, Sha256MismatchNamesBothHashes) {
  TempDir t;
  auto card = copy_model(t.path, [](nlohmann::json& c) { c["sha256"] = std::string(64, 'a'); });
  std::string msg = model_error_of([&] { LocNet(LocNetConfig{card, 1, true}); });
  EXPECT_NE(msg.find(std::string(64, 'a')), std::string::npos) << msg;
  EXPECT_NE(msg.find(read_card(kCard).sha256), std::string::npos) << msg;
  EXPECT_NO_THROW(LocNet(LocNetConfig{card, 1, false}));
}

TEST(LocNetErrors, WrongShapedModelsAreRefused) {
  auto bad = kData / "bad";
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{bad / "five_classes.json", 1, true}); }).find("not 1x10"),
            std::string::npos);
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{bad / "gray_input.json", 1, true}); }).find("1x3x64x64"),
            std::string::npos);
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{bad / "logits.json", 1, true}); }).find("probabilit"),
            std::string::npos);
}

TEST(LocNetErrors, CardMustMatchTheModel) {
  TempDir t;
  auto wrong_size = copy_model(t.path, [](nlohmann::json& c) { c["input"]["width"] = 96; });
  EXPECT_NE(model_error_of([&] { LocNet(LocNetConfig{wrong_size, 1, true}); }).find("1x3x64x96"), std::string::npos);
}

TEST(LocNetErrors, CardFieldsAreChecked) {
  TempDir t;
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
  };
  std::vector<Case> cases = {
      {"classes[3]", [](nlohmann::json& c) { std::swap(c["classes"][3], c["classes"][5]); }},
      {"'classes'", [](nlohmann::json& c) { c["classes"].erase(9); }},
      {"channel_order", [](nlohmann::json& c) { c["input"]["channel_order"] = "BGR"; }},
      {"input.std", [](nlohmann::json& c) { c["input"]["std"][1] = 0; }},
      {"input.mean", [](nlohmann::json& c) { c["input"]["mean"] = {0.5, 0.5}; }},
      {"'sha256'", [](nlohmann::json& c) { c["sha256"] = "xyz"; }},
      {"'model'", [](nlohmann::json& c) { c.erase("model"); }},
      {"input.channels", [](nlohmann::json& c) { c["input"]["channels"] = 1; }},
      {"'output.name'", [](nlohmann::json& c) { c["output"].erase("name"); }},
  };
  for (const auto& c : cases) {
    fs::remove_all(t.path);
    fs::create_directories(t.path);
    auto card = copy_model(t.path, c.edit);
    std::string msg = model_error_of([&] { LocNet(LocNetConfig{card, 1, true}); });
    EXPECT_NE(msg.find(c.what), std::string::npos) << c.what << ": " << msg;
  }
  fs::remove_all(t.path);
  fs::create_directories(t.path);
  write_text(t.path / "locnet.json", "{ not json");
  EXPECT_NE(model_error_of([&] { read_card(t.path / "locnet.json"); }).find("not valid JSON"), std::string::npos);
}

TEST(LocNetErrors, OutputNameMustExist) {
  TempDir t;
  auto card = copy_model(t.path, [](nlohmann::json& c) { c["output"]["name"] = "no_such_blob"; });
  EXPECT_FALSE(model_error_of([&] { LocNet(LocNetConfig{card, 1, true}); }).empty());
}

// --- refused images -------------------------------------------------------------------------------

TEST(LocNetImages, UnreadableFilesAreImageErrors) {
  TempDir t;
  EXPECT_THROW(anv1::read_image(t.path / "missing.png"), ImageError);
  write_text(t.path / "garbage.png", "\x89PNG\r\n\x1a\n but then nothing sensible");
  EXPECT_THROW(anv1::read_image(t.path / "garbage.png"), ImageError);
  std::string good = read_text(kData / "ref_0.png");
  write_text(t.path / "truncated.png", good.substr(0, good.size() / 3));
  EXPECT_THROW(anv1::read_image(t.path / "truncated.png"), ImageError);
  EXPECT_THROW(anv1::read_image(t.path), ImageError) << "a folder is not an image";
}

TEST(LocNetImages, InconsistentImagesAreRefusedNotRead) {
  LocNet net = shipped();
  Image short_data(64, 64, 3);
  short_data.data.resize(100);
  EXPECT_THROW(net.classify(short_data), ImageError);
  Image empty;
  EXPECT_THROW(net.classify(empty), ImageError);
  Image two = Image(4, 4, 1);
  two.channels = 2;
  two.data.resize(32);
  EXPECT_THROW(net.classify(two), ImageError);
  // In a batch, the message names the bad image.
  std::vector<Image> batch = {Image(64, 64, 3), short_data};
  try {
    net.classify(batch);
    FAIL();
  } catch (const ImageError& e) {
    EXPECT_NE(std::string(e.what()).find("image 1"), std::string::npos) << e.what();
  }
}

TEST(LocNetImages, PngRoundTripKeepsChannelsAndOrder) {
  TempDir t;
  for (int ch : {1, 3, 4}) {
    Image img(5, 3, ch);
    for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 17 + 3);
    anv1::write_png(img, t.path / "x.png");
    Image back = anv1::read_image(t.path / "x.png");
    EXPECT_EQ(back.channels, ch);
    EXPECT_EQ(back.width, 5);
    EXPECT_EQ(back.height, 3);
    EXPECT_EQ(back.data, img.data);
  }
  EXPECT_THROW(anv1::write_png(Image(2, 2, 3), t.path / "no" / "such" / "dir.png"), ImageError);
}
