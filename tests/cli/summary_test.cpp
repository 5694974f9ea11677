// summary.json's header: the same keys for every command; the command line as typed, never a token.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "summary.hpp"

namespace anv1::cli {
namespace {

void record(std::vector<std::string> words) {
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  set_command_line(static_cast<int>(argv.size()), argv.data());
}

TEST(Summary, TheHeaderHasTheSameKeysForEveryCommand) {
  record({"anv1", "center", "--seed", "3"});
  const nlohmann::json h = summary_header({"center", {3}, 15, 2, nullptr});
  std::vector<std::string> keys;
  for (const auto& item : h.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"command", "command_line", "mpi", "population", "seconds", "seeds",
                                            "threads", "version"}));
  EXPECT_EQ(h["command_line"], "anv1 center --seed 3");
  EXPECT_EQ(h["seeds"], nlohmann::json::array({3}));
  EXPECT_TRUE(h["mpi"].is_null());
  EXPECT_GE(h["seconds"].get<double>(), 0.0);
}

TEST(Summary, TheCommandLineQuotesWhatAShellWouldSplitAndHidesTokens) {
  record({"anv1", "center", "--out", "my runs/it's", "--auth-token", "s3cret", "--token=s3cret", "--auth-user", "nao"});
  EXPECT_EQ(command_line(), "anv1 center --out 'my runs/it'\\''s' --auth-token '<hidden>' '--token=<hidden>' "
                            "--auth-user nao");
  EXPECT_EQ(command_line().find("s3cret"), std::string::npos);
}

}  // namespace
}  // namespace anv1::cli
