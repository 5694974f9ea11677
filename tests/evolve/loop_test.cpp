#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "anv1/evolve.hpp"
#include "support/temp_dir.hpp"

using namespace anv1;
namespace fs = std::filesystem;

namespace {

// Fitness rises as weights approach 0.3, plus noise that depends only on (seed, generation, individual):
// a stand-in for a stochastic simulator.
class ToyTask : public Task {
 public:
  std::atomic<int> calls{0};
  Evaluation evaluate(const Population& pop, const EvalContext& ctx) override {
    ++calls;
    Evaluation e;
    e.fitness.resize(static_cast<std::size_t>(pop.cols()));
    ctx.pool->parallel_for(static_cast<int>(pop.cols()), [&](int i) {
      Rng noise(derive_seed(ctx.seed, {static_cast<std::uint64_t>(ctx.generation), static_cast<std::uint64_t>(i)}));
      double d = (pop.col(i).array() - 0.3f).square().sum();
      e.fitness[static_cast<std::size_t>(i)] = 100.0 / (1.0 + d) + noise.uniform(0, 0.1);
    });
    e.metrics = {{"calls", static_cast<double>(calls)}};
    return e;
  }
};

std::vector<double> bests(const Evolution& ev) {
  std::vector<double> b;
  for (auto& r : ev.history()) b.push_back(r.best);
  return b;
}

}  // namespace

TEST(Evolution, SameSeedGivesIdenticalRunsWithOneAndTwoThreads) {
  std::vector<double> results[2];
  Population final_pop[2];
  for (int t = 1; t <= 2; ++t) {
    Anv1Strategy s({}, MlpShape({3, 8, 1}), 42);
    ToyTask task;
    EvolutionConfig cfg;
    cfg.seed = 42;
    cfg.threads = t;
    cfg.max_generations = 12;
    Evolution ev(s, task, cfg);
    ev.run();
    results[t - 1] = bests(ev);
    final_pop[t - 1] = s.ask();
  }
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(final_pop[0], final_pop[1]);
}

TEST(Evolution, Anv1ImprovesOnTheToyTaskAndNeverLosesItsWinner) {
  Anv1Strategy s({}, MlpShape({3, 8, 1}), 3);
  ToyTask task;
  EvolutionConfig cfg;
  cfg.max_generations = 40;
  Evolution ev(s, task, cfg);
  ev.run();
  auto b = bests(ev);
  EXPECT_GT(b.back(), b.front() * 1.5);
  // The Winner is re-evaluated each generation: the best can only drop by the noise (0.1).
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_GT(b[i], b[i - 1] - 0.1) << i;
}

TEST(Evolution, StopsByRuleTargetOrLimit) {
  {
    Anv1Strategy s({}, MlpShape({3, 4, 1}), 1);
    ToyTask task;
    EvolutionConfig cfg;
    cfg.max_generations = 5;
    Evolution ev(s, task, cfg);
    ev.run();
    EXPECT_EQ(ev.history().size(), 5u);
    EXPECT_FALSE(ev.converged());
    EXPECT_EQ(ev.stop_reason(), "generation limit");
    EXPECT_THROW(ev.step(), std::logic_error);
  }
  {
    Anv1Strategy s({}, MlpShape({3, 4, 1}), 1);
    ToyTask task;
    EvolutionConfig cfg;
    cfg.max_generations = 50;
    cfg.stop_when = stop_when_count_at_least(0.0, 10);  // true at once
    cfg.stop_when_description = "10 at >= 0";
    Evolution ev(s, task, cfg);
    ev.run();
    EXPECT_EQ(ev.history().size(), 1u);
    EXPECT_TRUE(ev.converged());
    EXPECT_EQ(ev.stop_reason(), "10 at >= 0");
  }
}

TEST(Evolution, ResumedRunEqualsUninterruptedRun) {
  anv1::test::TempDir scratch;
  const fs::path& dir = scratch.path;
  for (int kind = 0; kind < 2; ++kind) {
    auto make = [&]() -> std::unique_ptr<Strategy> {
      if (kind == 0) return std::make_unique<Anv1Strategy>(Anv1Config{}, MlpShape({3, 8, 1}), 9);
      return std::make_unique<BatchuStrategy>(BatchuConfig{}, MlpShape({3, 8, 1}), 9);
    };
    EvolutionConfig cfg;
    cfg.seed = 9;
    cfg.max_generations = 10;
    auto s1 = make();
    ToyTask t1;
    Evolution full(*s1, t1, cfg);
    full.run();

    auto s2 = make();
    ToyTask t2;
    Evolution first(*s2, t2, cfg);
    for (int g = 0; g < 4; ++g) first.step();
    first.save_checkpoint(dir / "ckpt");

    auto s3 = make();
    ToyTask t3;
    Evolution resumed(*s3, t3, cfg);
    resumed.load_checkpoint(dir / "ckpt");
    EXPECT_EQ(resumed.history().size(), 4u);
    resumed.run();
    EXPECT_EQ(bests(resumed), bests(full));
    EXPECT_EQ(s3->ask(), s1->ask());
    EXPECT_EQ(resumed.champion(), full.champion());
    EXPECT_EQ(resumed.champion_fitness(), full.champion_fitness());
  }
}

TEST(Evolution, CorruptedTruncatedOrForeignCheckpointsAreRejectedAndChangeNothing) {
  anv1::test::TempDir scratch;
  const fs::path& dir = scratch.path;
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 5);
  ToyTask task;
  EvolutionConfig cfg;
  cfg.seed = 5;
  Evolution ev(s, task, cfg);
  ev.step();
  ev.step();
  ev.save_checkpoint(dir / "good");
  std::string bytes = read_file(dir / "good");

  Anv1Strategy s2({}, MlpShape({3, 4, 1}), 5);
  Evolution fresh(s2, task, cfg);
  const Population before = s2.ask();
  auto expect_rejected = [&](const std::string& content, const std::string& needle) {
    atomic_write_file(dir / "bad", content);
    try {
      fresh.load_checkpoint(dir / "bad");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(s2.ask(), before);
    EXPECT_TRUE(fresh.history().empty());
  };
  expect_rejected(bytes.substr(0, bytes.size() / 2), "truncated");
  expect_rejected("", "not an anv1 checkpoint");
  expect_rejected("hello world, this is not a checkpoint", "not an anv1 checkpoint");
  std::string flipped = bytes;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x5a);
  expect_rejected(flipped, "checksum");
  EXPECT_THROW(fresh.load_checkpoint(dir / "missing"), FormatError);

  // A checkpoint of another seed or shape is refused by name.
  EvolutionConfig other = cfg;
  other.seed = 6;
  Anv1Strategy s3({}, MlpShape({3, 4, 1}), 6);
  Evolution ev3(s3, task, other);
  try {
    ev3.load_checkpoint(dir / "good");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("seed"), std::string::npos);
  }
  Anv1Strategy s4({}, MlpShape({3, 5, 1}), 5);
  Evolution ev4(s4, task, cfg);
  EXPECT_THROW(ev4.load_checkpoint(dir / "good"), FormatError);
}

// A run started from a strategy saved at generation 4 (Python's save, the CLI's --init-state) goes on
// as the uninterrupted run: records numbered from 4, the limit counted on the strategy's generations,
// and its own checkpoints resume.
TEST(Evolution, ARunFromASavedStrategyContinuesTheUninterruptedRun) {
  anv1::test::TempDir scratch;
  EvolutionConfig cfg;
  cfg.seed = 9;
  cfg.max_generations = 10;
  Anv1Strategy s1({}, MlpShape({3, 8, 1}), 9);
  ToyTask t1;
  Evolution full(s1, t1, cfg);
  full.run();

  Anv1Strategy s2({}, MlpShape({3, 8, 1}), 9);
  ToyTask t2;
  ThreadPool pool(1);
  for (int g = 0; g < 4; ++g) s2.tell(t2.evaluate(s2.ask(), EvalContext{cfg.seed, g, &pool}).fitness);
  s2.save(scratch.path / "state");

  Anv1Strategy s3({}, MlpShape({3, 8, 1}), 9);
  s3.restore(read_strategy_state(scratch.path / "state"));
  ToyTask t3;
  Evolution rest(s3, t3, cfg);
  for (int g = 0; g < 2; ++g) rest.step();
  rest.save_checkpoint(scratch.path / "ckpt");
  Anv1Strategy s4({}, MlpShape({3, 8, 1}), 9);
  ToyTask t4;
  Evolution resumed(s4, t4, cfg);
  resumed.load_checkpoint(scratch.path / "ckpt");  // a history that begins at generation 4
  resumed.run();
  ASSERT_EQ(resumed.history().size(), 6u);
  EXPECT_EQ(resumed.history().front().generation, 4);
  EXPECT_EQ(resumed.stop_reason(), "generation limit");
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(resumed.history()[i].best, full.history()[i + 4].best) << i;
    EXPECT_EQ(resumed.history()[i].mean, full.history()[i + 4].mean) << i;
  }
  EXPECT_EQ(s4.ask(), s1.ask());
  // The state embedded in a checkpoint reads back as the strategy's own.
  EXPECT_TRUE(read_strategy_state(scratch.path / "ckpt") == s3.state());
}

// A history may begin after generation 0, but its records stay consecutive and its champion inside it.
TEST(Evolution, AHistoryFromALaterGenerationIsCheckedFromItsFirstRecord) {
  CheckpointState st;
  for (int g = 4; g < 7; ++g) {
    GenerationRecord r;
    r.generation = g;
    r.best = g;
    st.history.push_back(r);
  }
  st.has_champion = true;
  st.champion_generation = 6;
  st.champion_fitness = 6;
  EXPECT_EQ(checkpoint_problem(st, 10), "");
  st.history[2].generation = 8;
  EXPECT_EQ(checkpoint_problem(st, 10), "history record 2 is generation 8, not 6");
  st.history[2].generation = 6;
  st.champion_generation = 3;
  EXPECT_EQ(checkpoint_problem(st, 10), "champion is from generation 3, not in 4..6");
}

// read_strategy_state takes a strategy-state file or a checkpoint, and nothing else.
TEST(Evolution, ReadStrategyStateRefusesOtherFiles) {
  anv1::test::TempDir scratch;
  atomic_write_file(scratch.path / "junk", std::string(40, 'x'));
  EXPECT_THROW(read_strategy_state(scratch.path / "missing"), FileError);
  try {
    read_strategy_state(scratch.path / "junk");
    ADD_FAILURE() << "accepted junk";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("neither an anv1 strategy state nor a checkpoint"), std::string::npos) << e.what();
  }
}

TEST(Evolution, ACheckpointWithAValidChecksumButBrokenInvariantsIsRefusedAndChangesNothing) {
  anv1::test::TempDir scratch;
  const fs::path& dir = scratch.path;
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 5);
  ToyTask task;
  EvolutionConfig cfg;
  cfg.seed = 5;
  Evolution ev(s, task, cfg);
  for (int g = 0; g < 3; ++g) ev.step();
  const CheckpointState good = ev.checkpoint_state();

  Anv1Strategy s2({}, MlpShape({3, 4, 1}), 5);
  Evolution fresh(s2, task, cfg);
  const std::string strategy_before = s2.state();
  auto expect_rejected = [&](const std::string& needle, const std::function<void(CheckpointState&)>& edit) {
    CheckpointState st = good;
    edit(st);
    write_container_file(dir / "bad", kCheckpointKind, encode_checkpoint_payload(st));
    try {
      fresh.load_checkpoint(dir / "bad");
      ADD_FAILURE() << "accepted: " << needle;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_TRUE(s2.state() == strategy_before) << "the strategy changed: " << needle;
    EXPECT_TRUE(fresh.history().empty()) << needle;
    EXPECT_FALSE(fresh.done()) << needle;
  };
  expect_rejected("has a champion but no history", [](CheckpointState& st) {
    st.history.clear();  // the crash: an empty history marked converged
    st.converged = true;
    st.stop_reason = "7 of 15 at the maximum";
  });
  expect_rejected("stopped ('target fitness reached') before any generation", [](CheckpointState& st) {
    st.history.clear();
    st.has_champion = false;
    st.champion = Genome();
    st.stop_reason = "target fitness reached";
  });
  expect_rejected("history record 1 is generation 2", [](CheckpointState& st) { st.history[1].generation = 2; });
  const int n = s.population_size();
  expect_rejected("history record 2 has Winner " + std::to_string(n) + ", not in 0.." + std::to_string(n - 1),
                  [n](CheckpointState& st) { st.history[2].winner = n; });
  expect_rejected("history record 0 has a non-finite fitness",
                  [](CheckpointState& st) { st.history[0].mean = std::nan(""); });
  expect_rejected("mutation resistance outside [0, 1]", [](CheckpointState& st) { st.history[0].resistance = 2; });
  expect_rejected("history record 1 has metrics [], generation 0 has [calls]",
                  [](CheckpointState& st) { st.history[1].metrics.clear(); });
  expect_rejected("history record 2 has metrics [other]",
                  [](CheckpointState& st) { st.history[2].metrics[0].first = "other"; });
  expect_rejected("champion is from generation 3, not in 0..2",
                  [](CheckpointState& st) { st.champion_generation = 3; });
  expect_rejected("is not the history's best", [](CheckpointState& st) { st.champion_fitness += 1; });
  expect_rejected("marked converged without a stop reason", [](CheckpointState& st) { st.converged = true; });
  expect_rejected("strategy state: state is at generation 0, the history continues at generation 3",
                  [&](CheckpointState& st) { st.strategy_state = strategy_before; });

  // The untouched state still loads, so each refusal above is the one edit's.
  write_container_file(dir / "good", kCheckpointKind, encode_checkpoint_payload(good));
  fresh.load_checkpoint(dir / "good");
  EXPECT_EQ(fresh.history().size(), 3u);
  EXPECT_TRUE(s2.state() == s.state());
}

TEST(Evolution, TaskReturningNonFiniteFitnessIsAnError) {
  struct NanTask : Task {
    Evaluation evaluate(const Population& p, const EvalContext&) override {
      Evaluation e;
      e.fitness.assign(static_cast<std::size_t>(p.cols()), 1.0);
      e.fitness[2] = std::nan("");
      return e;
    }
  } task;
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 5);
  Evolution ev(s, task, {});
  EXPECT_THROW(ev.step(), std::runtime_error);
  EXPECT_EQ(s.generation(), 0);
}

TEST(Evolution, GenerationsCsvHasTheDocumentedColumns) {
  anv1::test::TempDir scratch;
  const fs::path& dir = scratch.path;
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 5);
  ToyTask task;
  EvolutionConfig cfg;
  cfg.max_generations = 3;
  Evolution ev(s, task, cfg);
  ev.run();
  write_generations_csv(dir / "g.csv", ev.history());
  std::ifstream in(dir / "g.csv");
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "generation,best,normalized_score,min,calls,mutation_resistance,seconds");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3);
}


TEST(Evolution, GenerationsCsvRefusesRecordsWhoseMetricsDifferFromTheFirst) {
  anv1::test::TempDir scratch;
  const fs::path csv = scratch.path / "g.csv";
  atomic_write_file(csv, "kept\n");
  GenerationRecord a, b;
  a.metrics = {{"at_max", 1}, {"perception_accuracy", 0.5}};
  b.generation = 1;
  b.metrics = {{"at_max", 2}};  // a metric left out: its values would shift under the wrong header
  auto expect_refused = [&](const std::vector<GenerationRecord>& h, const std::string& needle) {
    try {
      write_generations_csv(csv, h);
      ADD_FAILURE() << "written: " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(read_file(csv), "kept\n");
  };
  expect_refused({a, b}, "generation 1 has metrics [at_max], generation 0 has [at_max,perception_accuracy]");
  b.metrics = {{"perception_accuracy", 0.5}, {"at_max", 2}};  // same names, another order
  expect_refused({a, b}, "generation 1 has metrics [perception_accuracy,at_max]");
  b.metrics = a.metrics;
  write_generations_csv(csv, {a, b});
  EXPECT_EQ(read_file(csv).substr(0, 52), "generation,best,normalized_score,min,at_max,percepti");
}

TEST(Evolution, ATaskWhoseMetricsChangeBetweenGenerationsStopsTheRunBeforeItsRecord) {
  struct FickleTask : Task {
    int calls = 0;
    Evaluation evaluate(const Population& p, const EvalContext&) override {
      Evaluation e;
      e.fitness.assign(static_cast<std::size_t>(p.cols()), 1.0);
      e.metrics.emplace_back("at_max", 0);
      if (calls++ == 0) e.metrics.emplace_back("perception_accuracy", 1);  // only in generation 0
      return e;
    }
  } task;
  Anv1Strategy s({}, MlpShape({3, 4, 1}), 5);
  Evolution ev(s, task, {});
  ev.step();
  try {
    ev.step();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("generation 1 has metrics [at_max], generation 0 has"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ev.history().size(), 1u);
  EXPECT_EQ(s.generation(), 1);
}
