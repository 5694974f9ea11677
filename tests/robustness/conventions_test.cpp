// One set of conventions for every command (docs/cli.md): every flag a command's --help shows is on
// the conventions page, old names stay hidden, stdout is the result as one JSON line (nothing with
// --quiet), and every summary.json starts with the same header.
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cli_case.hpp"

namespace anv1::robustness {
namespace {

// Each command and the start of its paragraph in docs/cli.md's "Every command's flags".
const std::vector<std::pair<std::string, std::string>> kCommands = {
    {"flappy train", "`flappy train`:"}, {"flappy play", "`flappy play`:"},  {"flappy compare", "`flappy compare`:"},
    {"dataset", "`dataset`:"},           {"locnet classify", "`locnet classify"}, {"locnet eval", "`locnet classify"},
    {"center", "`center`:"},             {"track", "`track`:"},              {"lifelong", "`lifelong`:"},
    {"reproduce", "`reproduce`:"},       {"nao probe", "`nao probe"},        {"nao sim", "`nao sim`:"}};

std::set<std::string> help_flags(const std::string& command) {
  const CliResult r = run_cli(command + " --help");
  EXPECT_EQ(r.code, 0) << command;
  std::set<std::string> flags;
  const std::regex flag(R"(^  (?:-h,)?(--[a-z0-9-]+))");
  std::size_t start = 0;
  while (start < r.out.size()) {
    std::size_t end = r.out.find('\n', start);
    if (end == std::string::npos) end = r.out.size();
    std::smatch m;
    const std::string line = r.out.substr(start, end - start);
    if (std::regex_search(line, m, flag) && m[1] != "--help") flags.insert(m[1]);
    start = end + 1;
  }
  return flags;
}

std::string paragraph(const std::string& page, const std::string& opening) {
  const std::size_t at = page.find("\n" + opening);
  if (at == std::string::npos) return "";
  return page.substr(at + 1, page.find("\n\n", at + 1) - at - 1);
}

TEST(Conventions, EveryFlagOfEveryCommandIsOnTheConventionsPage) {
  const std::string page = read_file(fs::path(ANV1_SOURCE_DIR) / "docs" / "cli.md");
  for (const auto& [command, opening] : kCommands) {
    const std::string listed = paragraph(page, opening);
    ASSERT_FALSE(listed.empty()) << "docs/cli.md has no paragraph for " << command;
    const std::set<std::string> flags = help_flags(command);
    EXPECT_GT(flags.size(), 2u) << command;
    for (const std::string& f : flags)
      EXPECT_NE(listed.find("`" + f + "`"), std::string::npos) << command << " " << f << " is not in docs/cli.md";
  }
}

TEST(Conventions, OldNamesWorkButAreNotInHelp) {
  for (const auto& [command, opening] : kCommands) {
    const std::set<std::string> flags = help_flags(command);
    for (const char* old : {"--max-generations", "--size", "--user", "--token", "--json"})
      EXPECT_EQ(flags.count(old), 0u) << command << " --help lists " << old;
  }
  // The names shared across commands: the head commands' credentials are the simulator's.
  for (const char* command : {"center", "track", "nao probe", "nao sim"})
    for (const char* f : {"--auth-user", "--auth-token"}) EXPECT_EQ(help_flags(command).count(f), 1u) << command << f;
  for (const auto& [command, opening] : kCommands) EXPECT_EQ(help_flags(command).count("--quiet"), 1u) << command;
}

// The evolving commands, each as small as it runs, into a folder of `dir` (no character a shell quotes).
struct SmallRun {
  std::string command, args;
  fs::path folder;
};

std::vector<SmallRun> small_runs(const fs::path& dir) {
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"flappy train", "flappy train --pop 4 --generations 2 --threads 1"},
      {"flappy compare", "flappy compare --seeds 1 --pop 4 --generations 2 --threads 1"},
      {"center", "center --perception oracle --pop 4 --converge-count 4 --generations 1 --threads 1"},
      {"track", "track --perception oracle --pop 4 --converge-count 4 --steps 4 --check-episodes 1 --generations 1 --threads 1"},
      {"reproduce", "reproduce --skip-flappy --center-seeds 1 --perception oracle --threads 2"}};
  std::vector<SmallRun> out;
  for (const auto& [command, args] : runs) {
    const fs::path folder = dir / command.substr(command.rfind(' ') + 1);
    out.push_back({command, args + " --out " + folder.string(), folder});
  }
  return out;
}

TEST(Conventions, StdoutIsSummaryJsonOnOneLineAndEverySummaryHasTheHeader) {
  Scratch s;
  for (const SmallRun& run : small_runs(s.path)) {
    const CliResult r = run_cli(run.args);
    ASSERT_EQ(r.code, 0) << run.command << ": " << r.err;
    EXPECT_EQ(line_count(r.out), 1) << run.command << ": " << r.out;
    const nlohmann::json summary = json_of(run.folder / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(r.out), summary) << run.command;
    for (const char* key : {"command", "command_line", "version", "seeds", "population", "threads", "seconds", "mpi"})
      EXPECT_TRUE(summary.contains(key)) << run.command << " lacks " << key;
    EXPECT_EQ(summary["command"], run.command);
    EXPECT_EQ(summary["command_line"], "anv1 " + run.args);
    EXPECT_TRUE(summary["seeds"].is_array()) << run.command;
    EXPECT_TRUE(summary["mpi"].is_null()) << run.command;
  }
}

TEST(Conventions, QuietPrintsNothingOnStdout) {
  Scratch s;
  for (const SmallRun& run : small_runs(s.path)) {
    const CliResult r = run_cli(run.args + " --quiet");
    ASSERT_EQ(r.code, 0) << run.command << ": " << r.err;
    EXPECT_EQ(r.out, "") << run.command;
  }
}

}  // namespace
}  // namespace anv1::robustness
