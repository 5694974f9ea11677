// Deeply nested JSON in every file the CLI reads (a schedule, a model card, a run folder's config.json):
// refused before parsing with one short line naming the file and the depth, exit 2, the user's files
// untouched. Printing such a value for the message used to recurse the stack away (SIGSEGV, no line).
#include <nlohmann/json.hpp>

#include "cli_case.hpp"

namespace anv1::robustness {

namespace {

using nlohmann::json;

std::string nested(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// A bad file's message is one line, and a short one: a value quoted in it is clipped.
void expect_short_line(const CliResult& r) {
  ASSERT_EQ(diagnostic_lines(r.err).size(), 1u) << r.err;
  EXPECT_LT(diagnostic_lines(r.err)[0].size(), 400u) << diagnostic_lines(r.err)[0].substr(0, 400);
}

const std::string kSchedulePrefix = R"({"format": "anv1 lifelong schedule", "version": 1, "phases": [)";

}  // namespace

TEST(NestedJson, AScheduleNested100000LevelsIsRefusedByDepth) {
  Scratch s;
  const fs::path file = s.path / "schedule.json", dir = s.path / "run";
  atomic_write_file(file, kSchedulePrefix + nested(100000) + "]}");
  const std::string before = tree_hash(s.path);
  const CliResult r = run_cli("lifelong --schedule '" + file.string() + "' --out '" + dir.string() + "'");
  expect_one_line_error(r, 2, "schedule '" + file.string() + "': nests arrays or objects 100002 levels deep (at most 64)");
  expect_short_line(r);
  EXPECT_EQ(tree_hash(s.path), before);
}

TEST(NestedJson, AScheduleValueWithinTheDepthIsQuotedClipped) {
  Scratch s;
  const fs::path file = s.path / "schedule.json";
  atomic_write_file(file, kSchedulePrefix + nested(60) + "]}");
  const CliResult r = run_cli("lifelong --schedule '" + file.string() + "' --out '" + (s.path / "run").string() + "'");
  expect_one_line_error(r, 2, "phases[0] must be an object, got [[[[");
  expect_short_line(r);
  EXPECT_NE(r.err.find("bytes)"), std::string::npos) << r.err;
}

TEST(NestedJson, AModelCardWithANestedClassIsRefused) {
  Scratch s;
  json card = json::parse(read_file(fs::path(ANV1_SOURCE_DIR) / "models" / "locnet.json"));
  card["model"] = (fs::path(ANV1_SOURCE_DIR) / "models" / "locnet.onnx").string();
  const fs::path file = s.path / "card.json";
  std::string text = card.dump();
  const std::string first = "\"top-left\"";
  text.replace(text.find(first), first.size(), nested(5000));
  atomic_write_file(file, text);
  const std::string image = std::string(ANV1_SOURCE_DIR) + "/tests/data/locnet/ref_0.png";
  for (const std::string& command : {"locnet classify '" + image + "'", "center --out '" + (s.path / "run").string() + "'"}) {
    const CliResult r = run_cli(command + " --model '" + file.string() + "'");
    expect_one_line_error(r, 2, "nests arrays or objects 5002 levels deep (at most 64)");
    expect_short_line(r);
  }
  // Within the bound, the message quotes the value clipped.
  text = card.dump();
  text.replace(text.find(first), first.size(), nested(40));
  atomic_write_file(file, text);
  const CliResult r = run_cli("locnet classify '" + image + "' --model '" + file.string() + "'");
  expect_one_line_error(r, 2, "classes[0] must be 'top-left'");
  expect_short_line(r);
  EXPECT_FALSE(fs::exists(s.path / "run"));
}

TEST(NestedJson, AResumedFolderWithANestedConfigIsRefusedAndKept) {
  Scratch s;
  const fs::path dir = s.path / "run";
  ASSERT_EQ(run_cli("flappy train --generations 2 --pop 6 --threads 1 --quiet --out '" + dir.string() + "'").code, 0);
  json config = json_of(dir / "config.json");
  std::string text = config.dump();
  text.insert(text.size() - 1, ", \"extra\": " + nested(100000));
  atomic_write_file(dir / "config.json", text);
  const std::string before = tree_hash(dir);
  const CliResult r = run_cli("flappy train --resume '" + dir.string() + "'");
  expect_one_line_error(r, 2, "config.json' nests arrays or objects 100001 levels deep (at most 64)");
  expect_short_line(r);
  EXPECT_EQ(tree_hash(dir), before);
  // Not JSON at all is bad input too (exit 2), like a config.json that lacks a key.
  atomic_write_file(dir / "config.json", "{\"algo\": ");
  expect_one_line_error(run_cli("flappy train --resume '" + dir.string() + "'"), 2, "is not valid JSON");
}

}  // namespace anv1::robustness
