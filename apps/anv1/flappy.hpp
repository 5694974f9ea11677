#pragma once
/// \file `anv1 flappy train | play | compare` as plain functions, for the CLI, `anv1 reproduce` and tests.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "anv1/env/flappy_game.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/tasks/flappy_presets.hpp"
#include "anv2_options.hpp"
#include "policy_options.hpp"
#include "enums.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// `anv1 flappy train`: one evolution run into a run folder.
struct FlappyTrainOptions : Anv2Settings, PolicySettings {
  StrategyKind algo = StrategyKind::Anv1;
  int pop = 50;
  int hidden = 0;             ///< 0 = the paper's: 50 for anv1, 7 for batchu
  int generations = 75;
  std::uint64_t seed = 1;
  int threads = 0;            ///< 0 = all cores; results do not depend on it
  int max_frames = 10000;     ///< frame cap per game
  double mutation_magnitude = kFlappyAnv1MutationMagnitude;  ///< anv1: a mutated weight gets U(-m, m) (not fixed by the paper)
  double init_scale = kFlappyAnv1InitScale;  ///< anv1: initial parameters ~ U(-s, s) (not fixed by the paper)
  double resistance_floor = 0.0;  ///< anv1: lowest mutation resistance (0: the paper's schedule, no floor)
  bool adaptive_magnitude = false;  ///< anv1: adapt the magnitude by the 1/5th success rule (not the paper's)
  double magnitude_min = kFlappyMagnitudeMin;  ///< anv1, adaptive: lowest magnitude
  double magnitude_max = kFlappyMagnitudeMax;  ///< anv1, adaptive: highest magnitude
  LayerSwapMode crossover = LayerSwapMode::Aliased;  ///< batchu: Aliased is the original code as written
  std::string out;
  std::string resume;
  /// A strategy state (Strategy::save, anv1.Anv1Strategy.save in Python) or a run's checkpoint.bin to
  /// start from: the run continues its generations; copied into the run folder as init_state.bin.
  std::string init_state;
  bool quiet = false;  ///< do not print the summary
  bool mpi = false;    ///< --mpi: spread each generation over the MPI job's ranks (not in config.json)
  std::set<std::string> given;  ///< flags given on the command line: with --resume, a setting given is checked
};
/// The option table of `anv1 flappy train`.
const OptionTable<FlappyTrainOptions>& flappy_train_table();
/// config.json's settings of a training run (with "command", "network", "game" and "version" beside), as
/// the table records them; --resume reads them back: a run continues as configured, unless
/// --generations is given, which raises the limit (and config.json then records it). Another setting
/// given with --resume must match.
void to_json(nlohmann::json& j, const FlappyTrainOptions& o);
void from_json(const nlohmann::json& j, FlappyTrainOptions& o);
/// config.json keys added after the first release: a run folder written before lacks them and resumes
/// with their defaults (which are what that build ran).
inline const std::set<std::string> kFlappyTrainKeysAddedLater = {"adaptive_magnitude", "magnitude_min",
                                                                  "magnitude_max", "anv2_without", "anv2_elite",
                                                                  "anv2_immigrants", "anv2_change_immigrants",
                                                                  "anv2_stagnation", "policy", "history",
                                                                  "memory_init"};
/// Runs (or resumes) a training run; returns summary.json's content. Bad input: ConfigError (a value out of
/// range, naming the library field) or UsageError, before any write.
nlohmann::json run_flappy_train(const FlappyTrainOptions& o);

/// Most seeds `anv1 flappy compare` runs (per algorithm); most --scale of `anv1 flappy play`.
inline constexpr int kFlappyMaxSeeds = 1000;
inline constexpr int kFlappyMaxScale = 8;

/// `anv1 flappy play`: one genome on the pipes of generation `generation` of a run with seed `seed`. For a
/// run's champion.genome (a training run folder's), --seed, --generation and --max-frames not given are
/// the run's: the champion replays the very game it scored its fitness on.
struct FlappyPlayOptions {
  std::string genome;
  std::uint64_t seed = 1;
  int generation = 0;
  int max_frames = 10000;
  std::string video;   ///< MJPG .avi to write (must not exist)
  std::string frames;  ///< folder for PNG frames (must not hold frames)
  int scale = 1;
  bool quiet = false;
  std::set<std::string> given;  ///< flags given on the command line; the others may come from the run
};
/// The option table of `anv1 flappy play` (nothing recorded: play writes no run folder).
const OptionTable<FlappyPlayOptions>& flappy_play_table();
/// Checks the values of `o` (ConfigError naming FlappyConfig.max_frames, --generation or --scale;
/// UsageError for --video with --frames) without reading or writing a file; returns the game to play.
FlappyConfig check_flappy_play(const FlappyPlayOptions& o);
/// Plays and returns {pipes, frames, fitness, death, ...}. Bad input: ConfigError or UsageError before any write.
nlohmann::json run_flappy_play(const FlappyPlayOptions& o);

/// `anv1 flappy compare`: ANv1 (3-50-1) and the baseline (3-7-1) over seeds first_seed, first_seed+1, ...
/// With --algo anv2 the ANv side is ANv2 on the same settings (its summary keys are named anv2_...).
struct FlappyCompareOptions : Anv2Settings {
  AnvKind algo = AnvKind::Anv1;  ///< the ANv side
  int seeds = 10;
  std::uint64_t first_seed = 1;
  int generations = 75;
  int pop = 50;
  int max_frames = 10000;
  int threads = 0;
  double anv1_mutation_magnitude = kFlappyAnv1MutationMagnitude;  ///< ANv1: a mutated weight gets U(-m, m)
  double anv1_init_scale = kFlappyAnv1InitScale;  ///< ANv1: initial parameters ~ U(-s, s)
  double anv1_resistance_floor = 0.0;              ///< ANv1: lowest mutation resistance (the paper's: none)
  bool anv1_adaptive_magnitude = false;            ///< ANv1: the 1/5th-rule magnitude (not the paper's)
  double anv1_magnitude_min = kFlappyMagnitudeMin;  ///< ANv1, adaptive: lowest magnitude
  double anv1_magnitude_max = kFlappyMagnitudeMax;  ///< ANv1, adaptive: highest magnitude
  LayerSwapMode baseline_crossover = LayerSwapMode::Aliased;  ///< baseline: Aliased is the original code as written
  std::string out;
  std::string resume;  ///< continue the comparison in this folder: finished runs are kept, the others resume
  bool quiet = false;
  bool mpi = false;    ///< --mpi: the runs one after another, each generation spread over the ranks
  std::set<std::string> given;  ///< flags given on the command line: with --resume, a setting given is checked
};
/// The option table of `anv1 flappy compare`.
const OptionTable<FlappyCompareOptions>& flappy_compare_table();
/// config.json's settings of a comparison (with "command", the two hidden sizes and "version" beside);
/// --resume reads them back. Each run checkpoints into <algo>_seed<N>.checkpoint.bin beside its CSV.
void to_json(nlohmann::json& j, const FlappyCompareOptions& o);
void from_json(const nlohmann::json& j, FlappyCompareOptions& o);
/// As kFlappyTrainKeysAddedLater, for a comparison's config.json.
inline const std::set<std::string> kFlappyCompareKeysAddedLater = {"anv1_adaptive_magnitude", "anv1_magnitude_min",
                                                                    "anv1_magnitude_max", "algo", "anv2_without",
                                                                    "anv2_elite", "anv2_immigrants",
                                                                    "anv2_change_immigrants", "anv2_stagnation"};
/// The smallest comparison whose summary judges the paper's claim (ratio >= 1.7): the paper's population
/// and generations over at least 10 seeds. Below it summary.json's claim_met is null ("not assessed").
inline constexpr int kClaimMinSeeds = 10;
inline constexpr int kClaimMinPop = 50;
inline constexpr int kClaimMinGenerations = 75;

/// Checks every setting of a comparison (ConfigError naming the library field, or --seeds) without
/// running or writing anything; run_flappy_compare does the same first.
void check_flappy_compare(const FlappyCompareOptions& o);

/// Runs the comparison; returns summary.json's content (key "ratio").
nlohmann::json run_flappy_compare(const FlappyCompareOptions& o);

/// One run of a comparison, as a whole run for an MPI rank ("flappy-unit"): spec {"options": its
/// FlappyTrainOptions}; writes (or continues) its <algo>_seed<N>.csv and .checkpoint.bin in `dir`.
void run_compare_unit(const nlohmann::json& spec, const std::filesystem::path& dir);

}  // namespace anv1::cli
