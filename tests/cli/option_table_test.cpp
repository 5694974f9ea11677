// One option table drives registration, --help's ranges, the field-to-flag names, config.json and
// what --resume keeps; each test breaks one of them.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "anv1/core/validate.hpp"
#include "option_table.hpp"

namespace anv1::cli {
namespace {

struct Opts {
  int pop = 10;
  int generations = 5;
  double rate = 0.5;
  std::uint64_t seed = 1;
  bool fast = false;
  bool scratch = true;
  std::string out, resume;
  std::set<std::string> given;
};

// The command's check: the library's words for pop (a field), the CLI's own for --rate.
void check(const Opts& o) {
  if (o.pop < 2 || o.pop > 100) throw ConfigError("Lib.population", "in 2..100", std::to_string(o.pop));
  require(o.rate > 0.0 && o.rate < 1.0, "--rate", "in (0, 1)", format_number(o.rate));
}

const OptionTable<Opts>& table() {
  static const OptionTable<Opts> t(
      {option<Opts>("--pop", "pop", &Opts::pop, "Population").field("Lib.population"),
       option<Opts>("--generations", "generations", &Opts::generations, "Limit").sets_on_resume().alias("--max-gen"),
       option<Opts>("--rate", "rate", &Opts::rate, "Rate"), option<Opts>("--seed", "seed", &Opts::seed, "Seed"),
       option<Opts>("--fast", "", &Opts::fast, "Fast"),
       negative_flag<Opts>("--no-scratch", "scratch", &Opts::scratch, "No scratch"),
       option<Opts>("--out", "", &Opts::out, "Out")},
      check);
  return t;
}

struct Parsed {
  Opts o;
  std::set<std::string> given;
};

Parsed parse(std::vector<std::string> args) {
  CLI::App app;
  Parsed p;
  table().add_to(app, p.o);
  args.insert(args.begin(), "x");
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());
  app.parse(static_cast<int>(argv.size()), argv.data());
  p.given = table().given(app);
  return p;
}

TEST(OptionTable, BindsEveryKindOfMember) {
  const Parsed p = parse({"--pop", "20", "--rate", "0.25", "--seed", "7", "--fast", "--no-scratch", "--out", "d"});
  EXPECT_EQ(p.o.pop, 20);
  EXPECT_EQ(p.o.rate, 0.25);
  EXPECT_EQ(p.o.seed, 7u);
  EXPECT_TRUE(p.o.fast);
  EXPECT_FALSE(p.o.scratch);
  EXPECT_EQ(p.o.out, "d");
}

TEST(OptionTable, AnAliasSetsTheMemberAndCountsAsItsFlag) {
  const Parsed p = parse({"--max-gen", "9"});
  EXPECT_EQ(p.o.generations, 9);
  EXPECT_EQ(p.given, (std::set<std::string>{"--generations"}));
}

TEST(OptionTable, HelpStatesTheRangeTheCheckEnforcesAndHidesAliases) {
  CLI::App app;
  Opts o;
  table().add_to(app, o);
  const std::string help = app.help();
  EXPECT_NE(help.find("Population; must be in 2..100"), std::string::npos) << help;  // via the field's flag
  EXPECT_NE(help.find("Rate; must be in (0, 1)"), std::string::npos) << help;  // the CLI's own check
  EXPECT_EQ(help.find("--max-gen"), std::string::npos) << help;
  EXPECT_EQ(table().requirement_of_flag("--pop"), "in 2..100");
  EXPECT_EQ(table().requirement_of_flag("--out"), "");
}

TEST(OptionTable, ALibraryFieldIsNamedByItsFlag) {
  Opts o;
  o.pop = 1;
  try {
    table().naming([&] { check(o); });
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--pop must be in 2..100, got 1");
  }
}

TEST(OptionTable, ConfigJsonHoldsTheRecordedOptionsAndReadsBack) {
  Opts o;
  o.pop = 30;
  o.scratch = false;
  o.fast = true;
  nlohmann::json j;
  table().write(j, o);
  EXPECT_EQ(j, (nlohmann::json{{"pop", 30}, {"generations", 5}, {"rate", 0.5}, {"seed", 1}, {"scratch", false}}));
  Opts back;
  table().read(j, back);
  EXPECT_EQ(back.pop, 30);
  EXPECT_FALSE(back.scratch);
  EXPECT_FALSE(back.fast);  // not recorded
  j.erase("rate");
  EXPECT_THROW(table().read(j, back), nlohmann::json::exception);
}

TEST(OptionTable, ResumeKeepsTheRecordedSettingsButTheLimit) {
  const auto kept = table().kept_on_resume();
  EXPECT_EQ(kept, (std::map<std::string, std::string>{
                      {"--pop", "pop"}, {"--rate", "rate"}, {"--seed", "seed"}, {"--no-scratch", "scratch"}}));
  EXPECT_EQ(table().set_on_resume(), (std::vector<std::pair<std::string, std::string>>{{"--generations", "generations"}}));
}

}  // namespace
}  // namespace anv1::cli
