// `anv1 flappy train | play | compare`: the paper's first experiment, ANv1 against the Batchu 2017
// baseline on Flappy Bird (Box2D). This file holds the three commands' option tables and registers
// them; each runs in its own file (flappy_train.cpp, flappy_play.cpp, flappy_compare.cpp).
#include <memory>
#include <string>

#include "cli.hpp"
#include "commands.hpp"
#include "flappy.hpp"
#include "flappy_run.hpp"

namespace anv1::cli {

const OptionTable<FlappyTrainOptions>& flappy_train_table() {
  using O = FlappyTrainOptions;
  static const OptionTable<O> table(
      {option<O>("--algo", "algo", &O::algo,
                 "anv1 (the paper's), anv2 (keeps searching; docs/anv2.md) or batchu (the Batchu 2017 baseline)"),
       option<O>("--pop", "pop", &O::pop, "Population size").field("Anv1Config.population").field("BatchuConfig.population"),
       option<O>("--hidden", "hidden", &O::hidden, "Hidden neurons (default or 0: the paper's, 50 for anv1, 7 for batchu)")
           .field("MlpShape.sizes[1]"),
       policy_option<O>("--policy"), policy_option<O>("--history"), policy_option<O>("--memory-init"),
       option<O>("--generations", "generations", &O::generations,
                 "Generations to run (with --resume: the new limit; without, the run's own)")
           .field("EvolutionConfig.max_generations")
           .sets_on_resume(),
       option<O>("--seed", "seed", &O::seed, "Random seed; the same seed gives the same run"),
       threads_option<O>(&O::threads).field("EvolutionConfig.threads").field("ThreadPool.threads"),
       option<O>("--max-frames", "max_frames", &O::max_frames, "Frame cap per game (ends games good birds would play forever)")
           .field("FlappyConfig.max_frames"),
       option<O>("--mutation-magnitude", "mutation_magnitude", &O::mutation_magnitude, "anv1: a mutated weight gets U(-m, m)")
           .field("Anv1Config.mutation_magnitude"),
       option<O>("--init-scale", "init_scale", &O::init_scale, "anv1: initial weights and biases ~ U(-s, s)")
           .field("Anv1Config.init.scale"),
       option<O>("--resistance-floor", "resistance_floor", &O::resistance_floor, "anv1: lowest mutation resistance (paper: 0)")
           .field("Anv1Config.resistance.floor"),
       option<O>("--adaptive-magnitude", "adaptive_magnitude", &O::adaptive_magnitude,
                 "anv1: adapt the mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the "
                 "paper's; starts at --mutation-magnitude; adds a mutation_magnitude column to generations.csv)"),
       option<O>("--magnitude-min", "magnitude_min", &O::magnitude_min, "anv1 with --adaptive-magnitude: lowest magnitude")
           .field("Anv1Config.magnitude.min"),
       option<O>("--magnitude-max", "magnitude_max", &O::magnitude_max, "anv1 with --adaptive-magnitude: highest magnitude")
           .field("Anv1Config.magnitude.max"),
       anv2_option<O>("--anv2-without", [](O& o) { o.algo = StrategyKind::Anv2; }),
       anv2_option<O>("--anv2-elite", [](O& o) { o.algo = StrategyKind::Anv2; }),
       anv2_option<O>("--anv2-immigrants", [](O& o) { o.algo = StrategyKind::Anv2; }),
       anv2_option<O>("--anv2-change-immigrants", [](O& o) { o.algo = StrategyKind::Anv2; }),
       anv2_option<O>("--anv2-stagnation", [](O& o) { o.algo = StrategyKind::Anv2; }),
       option<O>("--crossover", "crossover", &O::crossover,
                 "batchu: aliased (the original code as written, the baseline the paper ran: child 2 = a copy of "
                 "parent 2) or intended (swap W0 both ways)"),
       option<O>("--out", "", &O::out, "Run folder (must not hold a run yet)"),
       option<O>("--resume", "", &O::resume, "Continue the run in this folder from its checkpoint"),
       option<O>("--init-state", "", &O::init_state,
                 "Start from a saved strategy (a strategy-state file, e.g. from anv1.Anv1Strategy.save in Python, "
                 "or a run's checkpoint.bin): the run goes on from its generation up to --generations, on the "
                 "pipes of --seed; --algo, --pop and --hidden must match it"),
       quiet_option<O>(&O::quiet), mpi_option<O>(&O::mpi)},
      [](const O& o) { (void)flappy_run(o, 1); });
  return table;
}

void to_json(nlohmann::json& j, const FlappyTrainOptions& o) { flappy_train_table().write(j, o); }
void from_json(const nlohmann::json& j, FlappyTrainOptions& o) { flappy_train_table().read(j, o); }

const OptionTable<FlappyPlayOptions>& flappy_play_table() {
  using O = FlappyPlayOptions;
  static const OptionTable<O> table(
      {option<O>("--genome", "", &O::genome, "Genome file (e.g. DIR/champion.genome)").require(),
       option<O>("--seed", "", &O::seed, "Random seed of the run whose pipes are played"),
       option<O>("--generation", "", &O::generation,
                 "Which generation's pipes (with --seed; default for a run's champion: its generation)"),
       option<O>("--max-frames", "", &O::max_frames, "Frame cap").field("FlappyConfig.max_frames"),
       option<O>("--video", "", &O::video, "Write an MJPG .avi video of the game (not with --frames)"),
       option<O>("--frames", "", &O::frames, "Write PNG frames into this folder (not with --video)"),
       option<O>("--scale", "", &O::scale, "Enlarge the 288x512 screen"), quiet_option<O>(&O::quiet)},
      [](const O& o) { (void)check_flappy_play(o); });
  return table;
}

const OptionTable<FlappyCompareOptions>& flappy_compare_table() {
  using O = FlappyCompareOptions;
  static const OptionTable<O> table(
      {option<O>("--algo", "algo", &O::algo,
                 "The ANv side: anv1 (the paper's) or anv2 (keeps searching; docs/anv2.md), on the --anv1-* "
                 "settings"),
       option<O>("--seeds", "seeds", &O::seeds, "Seeds (runs per algorithm)"),
       option<O>("--first-seed", "first_seed", &O::first_seed, "Seeds are first-seed, first-seed + 1, ..."),
       option<O>("--generations", "generations", &O::generations, "Generations per run")
           .field("EvolutionConfig.max_generations"),
       option<O>("--pop", "pop", &O::pop, "Population size").field("Anv1Config.population").field("BatchuConfig.population"),
       option<O>("--max-frames", "max_frames", &O::max_frames, "Frame cap per game").field("FlappyConfig.max_frames"),
       option<O>("--anv1-mutation-magnitude", "anv1_mutation_magnitude", &O::anv1_mutation_magnitude,
                 "ANv1: a mutated weight gets U(-m, m)")
           .field("Anv1Config.mutation_magnitude"),
       option<O>("--anv1-init-scale", "anv1_init_scale", &O::anv1_init_scale, "ANv1: initial weights and biases ~ U(-s, s)")
           .field("Anv1Config.init.scale"),
       option<O>("--anv1-resistance-floor", "anv1_resistance_floor", &O::anv1_resistance_floor,
                 "ANv1: lowest mutation resistance (paper: 0)")
           .field("Anv1Config.resistance.floor"),
       option<O>("--anv1-adaptive-magnitude", "anv1_adaptive_magnitude", &O::anv1_adaptive_magnitude,
                 "ANv1: adapt the mutation magnitude by Rechenberg's 1/5th success rule on the Winner (not the "
                 "paper's; starts at --anv1-mutation-magnitude)"),
       option<O>("--anv1-magnitude-min", "anv1_magnitude_min", &O::anv1_magnitude_min,
                 "ANv1 with --anv1-adaptive-magnitude: lowest magnitude")
           .field("Anv1Config.magnitude.min"),
       option<O>("--anv1-magnitude-max", "anv1_magnitude_max", &O::anv1_magnitude_max,
                 "ANv1 with --anv1-adaptive-magnitude: highest magnitude")
           .field("Anv1Config.magnitude.max"),
       anv2_option<O>("--anv2-without", [](O& o) { o.algo = AnvKind::Anv2; }),
       anv2_option<O>("--anv2-elite", [](O& o) { o.algo = AnvKind::Anv2; }),
       anv2_option<O>("--anv2-immigrants", [](O& o) { o.algo = AnvKind::Anv2; }),
       anv2_option<O>("--anv2-change-immigrants", [](O& o) { o.algo = AnvKind::Anv2; }),
       anv2_option<O>("--anv2-stagnation", [](O& o) { o.algo = AnvKind::Anv2; }),
       option<O>("--baseline-crossover", "baseline_crossover", &O::baseline_crossover,
                 "Baseline crossover: aliased (the original code as written: child 2 = a copy of parent 2; the "
                 "baseline the paper ran) or intended (swap W0 both ways)"),
       threads_option<O>(&O::threads).field("ThreadPool.threads"),
       option<O>("--out", "", &O::out, "Output folder (must not hold a comparison yet)"),
       option<O>("--resume", "", &O::resume,
                 "Continue the comparison in this folder: finished runs are kept, the others continue from their "
                 "checkpoints"),
       quiet_option<O>(&O::quiet), mpi_option<O>(&O::mpi)},
      check_flappy_compare);
  return table;
}

void to_json(nlohmann::json& j, const FlappyCompareOptions& o) { flappy_compare_table().write(j, o); }
void from_json(const nlohmann::json& j, FlappyCompareOptions& o) { flappy_compare_table().read(j, o); }

void setup_flappy(CLI::App& root) {
  CLI::App* f = root.add_subcommand("flappy", "Flappy Bird on Box2D: train, replay, and the paper's ANv1-vs-baseline comparison");
  f->require_subcommand(1);
  add_table_command<FlappyTrainOptions>(
      *f, "train",
      "Evolve a Flappy policy into --out DIR (config.json, generations.csv, checkpoint.bin, champion.genome, "
      "summary.json, learning_curve.png). ANv1's mutation magnitude (default 3) and initial weights "
      "(default U(-30,30)) are not fixed by the paper; see --mutation-magnitude and --init-scale.",
      flappy_train_table(), [](const FlappyTrainOptions& o) { run_flappy_train(o); });
  add_table_command<FlappyPlayOptions>(
      *f, "play",
      "Replay a genome on the pipes of generation G of a run with seed S (a run's champion.genome: by default "
      "the game the champion scored in); prints its score as JSON",
      flappy_play_table(), [](const FlappyPlayOptions& o) { run_flappy_play(o); });
  add_table_command<FlappyCompareOptions>(
      *f, "compare",
      "The paper's first experiment: ANv1 (3-50-1) and the baseline (3-7-1), pop 50, over several seeds. "
      "Writes per-run CSVs, compare.png and summary.json (ratio = median over seeds of ANv1/baseline "
      "normalized score at the final generation)",
      flappy_compare_table(), [](const FlappyCompareOptions& o) { run_flappy_compare(o); });
}

}  // namespace anv1::cli
