// `anv1 flappy train | play | compare`: the paper's first experiment, ANv1 against the Batchu 2017
// baseline on Flappy Bird (Box2D). This file registers the three subcommands; each runs in its own
// file (flappy_train.cpp, flappy_play.cpp, flappy_compare.cpp).
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "enums.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"
#include "mpi_run.hpp"
#include "run_folder.hpp"

namespace anv1::cli {

namespace {

// Values outside every range, for the --help probes (requirement_of).
constexpr int kBadInt = std::numeric_limits<int>::min();
constexpr double kBadDouble = std::numeric_limits<double>::quiet_NaN();

// Library field -> flag, per subcommand.
const FlagNames kTrainFlags = {
    {"Anv1Config.population", "--pop"},
    {"BatchuConfig.population", "--pop"},
    {"MlpShape.sizes[1]", "--hidden"},
    {"EvolutionConfig.max_generations", "--generations"},
    {"EvolutionConfig.threads", "--threads"},
    {"ThreadPool.threads", "--threads"},
    {"FlappyConfig.max_frames", "--max-frames"},
    {"Anv1Config.mutation_magnitude", "--mutation-magnitude"},
    {"Anv1Config.init.scale", "--init-scale"},
    {"Anv1Config.resistance.floor", "--resistance-floor"},
    {"Anv1Config.magnitude.min", "--magnitude-min"},
    {"Anv1Config.magnitude.max", "--magnitude-max"},
};
const FlagNames kPlayFlags = {{"FlappyConfig.max_frames", "--max-frames"}};
const FlagNames kCompareFlags = {
    {"Anv1Config.population", "--pop"},
    {"BatchuConfig.population", "--pop"},
    {"EvolutionConfig.max_generations", "--generations"},
    {"ThreadPool.threads", "--threads"},
    {"FlappyConfig.max_frames", "--max-frames"},
    {"Anv1Config.mutation_magnitude", "--anv1-mutation-magnitude"},
    {"Anv1Config.init.scale", "--anv1-init-scale"},
    {"Anv1Config.resistance.floor", "--anv1-resistance-floor"},
    {"Anv1Config.magnitude.min", "--anv1-magnitude-min"},
    {"Anv1Config.magnitude.max", "--anv1-magnitude-max"},
};

// `help` with what the command's check requires of `flag` (set to a bad value by `spoil`).
std::string train_help(const std::string& flag, const std::string& help,
                       const std::function<void(FlappyTrainOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kTrainFlags, flag, [&] {
                            FlappyTrainOptions o;
                            spoil(o);
                            (void)flappy_run(o, 1);
                          }));
}
std::string play_help(const std::string& flag, const std::string& help,
                      const std::function<void(FlappyPlayOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kPlayFlags, flag, [&] {
                            FlappyPlayOptions o;
                            spoil(o);
                            (void)check_flappy_play(o);
                          }));
}
std::string compare_help(const std::string& flag, const std::string& help,
                         const std::function<void(FlappyCompareOptions&)>& spoil) {
  return with_requirement(help, requirement_of(kCompareFlags, flag, [&] {
                            FlappyCompareOptions o;
                            spoil(o);
                            check_flappy_compare(o);
                          }));
}

void setup_train(CLI::App& flappy) {
  auto t = std::make_shared<FlappyTrainOptions>();
  CLI::App* train = flappy.add_subcommand(
      "train",
      "Evolve a Flappy policy into --out DIR (config.json, generations.csv, checkpoint.bin, champion.genome, "
      "summary.json, learning_curve.png). ANv1's mutation magnitude (default 3) and initial weights "
      "(default U(-30,30)) are not fixed by the paper; see --mutation-magnitude and --init-scale.");
  add_enum_option(*train, "--algo", t->algo, "anv1 or batchu (the Batchu 2017 baseline)");
  train->add_option("--pop", t->pop, train_help("--pop", "Population size", [](auto& o) { o.pop = kBadInt; }))
      ->capture_default_str();
  train->add_option("--hidden", t->hidden,
                    train_help("--hidden", "Hidden neurons (default or 0: the paper's, 50 for anv1, 7 for batchu)",
                               [](auto& o) { o.hidden = kBadInt; }));
  train->add_option("--generations", t->generations,
                    train_help("--generations", "Generations to run (with --resume: the new limit; without, the run's own)",
                               [](auto& o) { o.generations = kBadInt; }))
      ->capture_default_str();
  add_seed(*train, t->seed);
  add_threads(*train, t->threads);
  train->add_option("--max-frames", t->max_frames,
                    train_help("--max-frames", "Frame cap per game (ends games good birds would play forever)",
                               [](auto& o) { o.max_frames = kBadInt; }))
      ->capture_default_str();
  train->add_option("--mutation-magnitude", t->mutation_magnitude,
                    train_help("--mutation-magnitude", "anv1: a mutated weight gets U(-m, m)",
                               [](auto& o) { o.mutation_magnitude = kBadDouble; }))
      ->capture_default_str();
  train->add_option("--init-scale", t->init_scale,
                    train_help("--init-scale", "anv1: initial weights and biases ~ U(-s, s)",
                               [](auto& o) { o.init_scale = kBadDouble; }))
      ->capture_default_str();
  train->add_option("--resistance-floor", t->resistance_floor,
                    train_help("--resistance-floor", "anv1: lowest mutation resistance (paper: 0)",
                               [](auto& o) { o.resistance_floor = kBadDouble; }))
      ->capture_default_str();
  train->add_flag("--adaptive-magnitude", t->adaptive_magnitude,
                  "anv1: adapt the mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the "
                  "paper's; starts at --mutation-magnitude; adds a mutation_magnitude column to generations.csv)");
  train->add_option("--magnitude-min", t->magnitude_min,
                    train_help("--magnitude-min", "anv1 with --adaptive-magnitude: lowest magnitude",
                               [](auto& o) { o.magnitude_min = kBadDouble; }))
      ->capture_default_str();
  train->add_option("--magnitude-max", t->magnitude_max,
                    train_help("--magnitude-max", "anv1 with --adaptive-magnitude: highest magnitude",
                               [](auto& o) { o.magnitude_max = kBadDouble; }))
      ->capture_default_str();
  add_enum_option(*train, "--crossover", t->crossover,
                  "batchu: aliased (the original code as written, the baseline the paper ran: child 2 = a copy of "
                  "parent 2) or intended (swap W0 both ways)");
  add_out(*train, t->out, false, "Run folder (must not hold a run yet)");
  train->add_option("--resume", t->resume, "Continue the run in this folder from its checkpoint");
  train->add_option("--init-state", t->init_state,
                    "Start from a saved strategy (a strategy-state file, e.g. from anv1.Anv1Strategy.save in Python, "
                    "or a run's checkpoint.bin): the run goes on from its generation up to --generations, on the "
                    "pipes of --seed; --algo, --pop and --hidden must match it");
  train->add_flag("--quiet", t->quiet, "Do not print the summary");
  add_mpi_flag(*train, t->mpi);
  train->callback([t, train] {
    t->given = given_flags(*train);
    naming_flags(kTrainFlags, [&] { run_flappy_train(*t); });
  });
}

void setup_play(CLI::App& flappy) {
  auto p = std::make_shared<FlappyPlayOptions>();
  CLI::App* play = flappy.add_subcommand(
      "play", "Replay a genome on the pipes of generation G of a run with seed S (a run's champion.genome: by default "
      "the game the champion scored in); prints its score as JSON");
  play->add_option("--genome", p->genome, "Genome file (e.g. DIR/champion.genome)")->required();
  add_seed(*play, p->seed);
  play->add_option("--generation", p->generation,
                   play_help("--generation", "Which generation's pipes (with --seed; default for a run's champion: its generation)", [](auto& o) { o.generation = kBadInt; }))
      ->capture_default_str();
  play->add_option("--max-frames", p->max_frames, play_help("--max-frames", "Frame cap", [](auto& o) { o.max_frames = kBadInt; }))
      ->capture_default_str();
  play->add_option("--video", p->video, "Write an MJPG .avi video of the game (not with --frames)");
  play->add_option("--frames", p->frames, "Write PNG frames into this folder (not with --video)");
  play->add_option("--scale", p->scale, play_help("--scale", "Enlarge the 288x512 screen", [](auto& o) { o.scale = kBadInt; }))
      ->capture_default_str();
  play->callback([p, play] {
    p->given = given_flags(*play);
    naming_flags(kPlayFlags, [&] { run_flappy_play(*p); });
  });
}

void setup_compare(CLI::App& flappy) {
  auto c = std::make_shared<FlappyCompareOptions>();
  CLI::App* cmp = flappy.add_subcommand(
      "compare",
      "The paper's first experiment: ANv1 (3-50-1) and the baseline (3-7-1), pop 50, over several seeds. "
      "Writes per-run CSVs, compare.png and summary.json (ratio = median over seeds of ANv1/baseline "
      "normalized score at the final generation)");
  cmp->add_option("--seeds", c->seeds,
                  compare_help("--seeds", "Seeds (runs per algorithm)", [](auto& o) { o.seeds = kBadInt; }))
      ->capture_default_str();
  add_u64_option(*cmp, "--first-seed", c->first_seed, "Seeds are first-seed, first-seed + 1, ...");
  cmp->add_option("--generations", c->generations,
                  compare_help("--generations", "Generations per run", [](auto& o) { o.generations = kBadInt; }))
      ->capture_default_str();
  cmp->add_option("--pop", c->pop, compare_help("--pop", "Population size", [](auto& o) { o.pop = kBadInt; }))
      ->capture_default_str();
  cmp->add_option("--max-frames", c->max_frames,
                  compare_help("--max-frames", "Frame cap per game", [](auto& o) { o.max_frames = kBadInt; }))
      ->capture_default_str();
  cmp->add_option("--anv1-mutation-magnitude", c->anv1_mutation_magnitude,
                  compare_help("--anv1-mutation-magnitude", "ANv1: a mutated weight gets U(-m, m)",
                               [](auto& o) { o.anv1_mutation_magnitude = kBadDouble; }))
      ->capture_default_str();
  cmp->add_option("--anv1-init-scale", c->anv1_init_scale,
                  compare_help("--anv1-init-scale", "ANv1: initial weights and biases ~ U(-s, s)",
                               [](auto& o) { o.anv1_init_scale = kBadDouble; }))
      ->capture_default_str();
  cmp->add_option("--anv1-resistance-floor", c->anv1_resistance_floor,
                  compare_help("--anv1-resistance-floor", "ANv1: lowest mutation resistance (paper: 0)",
                               [](auto& o) { o.anv1_resistance_floor = kBadDouble; }))
      ->capture_default_str();
  cmp->add_flag("--anv1-adaptive-magnitude", c->anv1_adaptive_magnitude,
                "ANv1: adapt the mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the "
                "paper's; starts at --anv1-mutation-magnitude)");
  cmp->add_option("--anv1-magnitude-min", c->anv1_magnitude_min,
                  compare_help("--anv1-magnitude-min", "ANv1 with --anv1-adaptive-magnitude: lowest magnitude",
                               [](auto& o) { o.anv1_magnitude_min = kBadDouble; }))
      ->capture_default_str();
  cmp->add_option("--anv1-magnitude-max", c->anv1_magnitude_max,
                  compare_help("--anv1-magnitude-max", "ANv1 with --anv1-adaptive-magnitude: highest magnitude",
                               [](auto& o) { o.anv1_magnitude_max = kBadDouble; }))
      ->capture_default_str();
  add_enum_option(*cmp, "--baseline-crossover", c->baseline_crossover,
                  "Baseline crossover: aliased (the original code as written: child 2 = a copy of parent 2; the "
                  "baseline the paper ran) or intended (swap W0 both ways)");
  add_threads(*cmp, c->threads);
  add_out(*cmp, c->out, false, "Output folder (must not hold a comparison yet)");
  cmp->add_option("--resume", c->resume, "Continue the comparison in this folder: finished runs are kept, the "
                                         "others continue from their checkpoints");
  add_mpi_flag(*cmp, c->mpi);
  cmp->callback([c, cmp] {
    c->given = given_flags(*cmp);
    naming_flags(kCompareFlags, [&] { run_flappy_compare(*c); });
  });
}

}  // namespace

void setup_flappy(CLI::App& root) {
  CLI::App* f = root.add_subcommand("flappy", "Flappy Bird on Box2D: train, replay, and the paper's ANv1-vs-baseline comparison");
  f->require_subcommand(1);
  setup_train(*f);
  setup_play(*f);
  setup_compare(*f);
}

}  // namespace anv1::cli
