// What the CLI says when a word or a value is wrong, in one line that names the
// user's own flag or word, and the help that states the same ranges the checks enforce.
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "anv1/env/flappy_render.hpp"
#include "anv1/imageio.hpp"
#include "cli_case.hpp"

namespace anv1::robustness {
namespace {

TEST(CliMessages, NegativeSeedIsRefusedNotWrapped) {
  Scratch s;
  const CliResult r = run_cli("flappy train --seed -5 --generations 1 --pop 2 --out '" + (s.path / "run").string() + "'");
  expect_one_line_error(r, 2, "--seed must be a whole number in 0..18446744073709551615, got '-5'");
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

TEST(CliMessages, SeedAtOrAbove2To64IsRefusedNotClamped) {
  expect_one_line_error(run_cli("dataset --out x --seed 18446744073709551616"), 2,
                        "--seed must be a whole number in 0..18446744073709551615, got '18446744073709551616'");
  expect_one_line_error(run_cli("nao sim --seed 99999999999999999999999"), 2, "--seed must be a whole number");
  expect_one_line_error(run_cli("flappy compare --first-seed -1 --out x"), 2, "--first-seed must be a whole number");
}

TEST(CliMessages, DatasetSceneAndSplitNamesAreChecked) {
  expect_one_line_error(run_cli("dataset --out x --scene fancy"), 2,
                        "--scene: unknown scene 'fancy' (known: plain, textured, mixed, photo)");
  expect_one_line_error(run_cli("dataset --out x --split val"), 2,
                        "--split: unknown texture split 'val' (known: train, test)");
  expect_one_line_error(run_cli("dataset --out x --textured 2"), 2, "--textured must be in [0, 1], got 2");
}

TEST(CliMessages, LargestSeedIsTaken) {
  Scratch s;
  const CliResult r = run_cli("flappy train --seed 18446744073709551615 --generations 1 --pop 2 --max-frames 10 --quiet --out '" +
                              (s.path / "run").string() + "'");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(CliMessages, UnknownCommandIsNamed) {
  expect_one_line_error(run_cli("foo"), 2, "unknown command 'foo' for 'anv1'; commands: flappy, dataset, locnet");
  expect_one_line_error(run_cli("flappy foo"), 2, "unknown command 'foo' for 'anv1 flappy'; commands: train, play, compare");
  // An option before the command is not taken for a missing command.
  expect_one_line_error(run_cli("--foo"), 2, "unknown option '--foo' for 'anv1'");
  expect_one_line_error(run_cli("flappy --pop 3 train"), 2, "unknown option '--pop' for 'anv1 flappy'");
}

TEST(CliMessages, MissingCommandListsTheChoices) {
  expect_one_line_error(run_cli(""), 2, "'anv1' needs a command: flappy, dataset");
  expect_one_line_error(run_cli("nao"), 2, "'anv1 nao' needs a command: probe, sim");
}

TEST(CliMessages, NonNumberSaysWhatTheFlagTakes) {
  expect_one_line_error(run_cli("flappy train --generations abc --out x"), 2,
                        "--generations must be an integer >= 1, got 'abc'");
  expect_one_line_error(run_cli("flappy train --pop 99999999999 --out x"), 2,
                        "--pop must be an integer in 2..1000000, got '99999999999'");
  expect_one_line_error(run_cli("flappy train --init-scale x --out x"), 2, "--init-scale must be a number in (0, 1000000], got 'x'");
}

TEST(CliMessages, NegativeThreadsIsTheUsersValue) {
  expect_one_line_error(run_cli("dataset --out x --threads -1"), 2, "--threads must be >= 0, got -1");
}

TEST(CliMessages, ProbeCameraIsNamedByItsFlag) {
  const CliResult r = run_cli("nao probe tcp://127.0.0.1:1 --camera 5");
  expect_one_line_error(r, 2, "--camera must be 0 (top) or 1 (bottom), got 5");
  EXPECT_EQ(r.err.find("CameraSettings"), std::string::npos) << r.err;
  expect_one_line_error(run_cli("nao probe tcp://127.0.0.1:1 --resolution 99"), 2, "--resolution must be");
  expect_one_line_error(run_cli("nao probe tcp://127.0.0.1:1 --color-space 99"), 2, "--color-space must be");
}

TEST(CliMessages, ProgressOffATerminalIsPlainLinesWithTheLastOne) {
  Scratch s;
  const CliResult r = run_cli("flappy train --generations 3 --pop 4 --max-frames 50 --quiet --out '" +
                              (s.path / "run").string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  // stderr is a file here: no carriage returns or escape codes, one line at the start and one at the end.
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\033'), std::string::npos) << r.err;
  EXPECT_EQ(line_count(r.err), 2) << r.err;
  EXPECT_NE(r.err.find(" 1/3  "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" 3/3  "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("best "), std::string::npos) << r.err;
}

TEST(CliMessages, CenterOnARobotWithoutATerminalSaysItWillNotPrompt) {
  Scratch s;
  // stdin is /dev/null: no one can press Enter, so the command says once that it does not ask.
  const CliResult r = run_cli("center --robot tcp://127.0.0.1:1 --out '" + (s.path / "run").string() + "'");
  EXPECT_EQ(r.code, 1) << r.err;  // nothing listens on port 1
  EXPECT_EQ(line_count(r.err), 2) << r.err;
  EXPECT_EQ(r.err.rfind("anv1: stdin is not a terminal: not asking to place the object before each start\n", 0), 0u)
      << r.err;
}

TEST(CliMessages, OutNamingAFileIsBadUsageInTrainAsInDataset) {
  Scratch s;
  std::ofstream(s.path / "file") << "mine";
  const std::string before = tree_hash(s.path);
  expect_one_line_error(run_cli("flappy train --generations 1 --out '" + (s.path / "file").string() + "'"), 2,
                        "--out '" + (s.path / "file").string() + "' is a file, not a folder");
  expect_one_line_error(run_cli("dataset --count 2 --out '" + (s.path / "file").string() + "'"), 2,
                        "--out '" + (s.path / "file").string() + "' is a file, not a folder");
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(CliMessages, UndecodableImageIsBadInputInEvalAsInClassify) {
  Scratch s;
  std::ofstream(s.path / "a.png") << "not a png";
  std::ofstream(s.path / "labels.csv") << "file,class_id\na.png,3\n";
  expect_one_line_error(run_cli("locnet classify '" + (s.path / "a.png").string() + "'"), 2, "cannot be decoded");
  expect_one_line_error(run_cli("locnet eval '" + s.path.string() + "' --png '" + (s.path / "cm.png").string() + "'"), 2,
                        "cannot be decoded");
  EXPECT_FALSE(fs::exists(s.path / "cm.png"));
}

TEST(CliMessages, BadRobotAddressIsBadUsage) {
  expect_one_line_error(run_cli("nao probe http://127.0.0.1:1"), 2,
                        "URL: expected a URL of the form tcp://host:port or tcps://host:port, got 'http://127.0.0.1:1'");
  Scratch s;
  expect_one_line_error(run_cli("center --robot tcp://nocolon --out '" + (s.path / "run").string() + "'"), 2,
                        "--robot: expected a URL of the form tcp://host:port or tcps://host:port, got 'tcp://nocolon'");
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

// A --model path that is not there is the user's bad input (exit 2) in every command that takes one.
TEST(CliMessages, MissingModelCardIsBadInputForEveryHeadCommand) {
  Scratch s;
  const std::string card = (s.path / "no.json").string(), out = " --out '" + (s.path / "run").string() + "'";
  for (const std::string command : {"center", "lifelong --seeds 1", "track"})
    expect_one_line_error(run_cli(command + " --model '" + card + "'" + out), 2,
                          "model card '" + card + "' not found (use --model CARD)");
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

TEST(CliMessages, ModelThatCannotRunIsOneLineWithoutOpenCvsLog) {
  const CliResult r = run_cli(std::string("locnet classify '") + ANV1_SOURCE_DIR + "/tests/data/locnet/ref_0.png' --model '" +
                              ANV1_SOURCE_DIR + "/tests/data/locnet/bad/gray_input.json'");
  expect_one_line_error(r, 1, "does not take a 1x3x64x64 input");
  EXPECT_EQ(r.err.find("[ERROR"), std::string::npos) << r.err;
}

// The requirement in "<flag> must be R, got V" (the error's one line).
std::string requirement_in(const std::string& err) {
  const std::size_t must = err.find(" must be "), got = err.rfind(", got ");
  return must == std::string::npos || got == std::string::npos ? "" : err.substr(must + 9, got - must - 9);
}

TEST(CliMessages, ThreadsHelpStatesTheCapTheCheckEnforces) {
  for (const auto& [command, too_many] : std::vector<std::pair<std::string, std::string>>{
           {"dataset --out x", "300"}, {"flappy train --out x", "2000"}, {"center --out x", "2000"}}) {
    const CliResult r = run_cli(command + " --threads " + too_many);
    expect_one_line_error(r, 2, "--threads must be in 1..");
    const std::string help = run_cli(command.substr(0, command.find(" --out")) + " --help").out;
    EXPECT_NE(help.find("must be 0 or " + requirement_in(r.err)), std::string::npos) << command << "\n" << help;
  }
}

TEST(CliMessages, ProbeHelpStatesTheCameraRangesTheCheckEnforces) {
  const std::string help = run_cli("nao probe --help").out;
  for (const char* flag : {"--camera", "--resolution", "--color-space"}) {
    const CliResult r = run_cli(std::string("nao probe tcp://127.0.0.1:1 ") + flag + " 99");
    expect_one_line_error(r, 2, std::string(flag) + " must be ");
    ASSERT_FALSE(requirement_in(r.err).empty()) << r.err;
    EXPECT_NE(help.find("must be " + requirement_in(r.err)), std::string::npos) << flag << "\n" << help;
  }
}

// A PNG cut short: the first 100 bytes of a valid one (the signature, IHDR, part of IDAT).
std::string truncated_png() {
  Image img(32, 32, 3);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
  return encode_png(img).substr(0, 100);
}

TEST(CliMessages, TruncatedPngIsOneLineWithTheDecodersReason) {
  Scratch s;
  std::ofstream(s.path / "cut.png", std::ios::binary) << truncated_png();
  const CliResult r = run_cli("locnet classify '" + (s.path / "cut.png").string() + "'");
  expect_one_line_error(r, 2, "image '" + (s.path / "cut.png").string() + "' cannot be decoded");
  EXPECT_EQ(r.err.rfind("anv1: error: ", 0), 0u) << "decoder text before the error: " << r.err;
}

TEST(CliMessages, DecoderPrintsNothingOnStderr) {
  // The library: libpng's own "libpng error: ..." is caught and carried in the ImageError.
  ::testing::internal::CaptureStderr();
  std::string message;
  try {
    (void)decode_image(truncated_png(), "cut");
  } catch (const ImageError& e) {
    message = e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(message.rfind("cut cannot be decoded", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(CliMessages, RecorderTakesAviOnlyAndSaysSoBeforeAnyCodec) {
  Scratch s;
  for (const char* name : {"game.mp4", "game"}) {
    ::testing::internal::CaptureStderr();
    try {
      FlappyRecorder rec(s.path / name, FlappyRecorder::Kind::Video);
      ADD_FAILURE() << name << " was taken";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("must be a .avi file"), std::string::npos) << e.what();
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << name;
  }
  // OpenCV's own MJPG writer: a video and no codec library's text.
  ::testing::internal::CaptureStderr();
  {
    FlappyRecorder rec(s.path / "game.avi", FlappyRecorder::Kind::Video);
    rec.write(Image(64, 48, 3));
    rec.write(Image(64, 48, 3));
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_GT(fs::file_size(s.path / "game.avi"), 100u);
}

}  // namespace
}  // namespace anv1::robustness
