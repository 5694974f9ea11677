#pragma once
/// \file `anv1 track`: tracking a moving object (anv1/tasks/track_task.hpp), as plain library code the
/// CLI calls.

#include <memory>
#include <nlohmann/json.hpp>

#include "anv1/tasks/track_task.hpp"
#include "head_command.hpp"
#include "head_sweep.hpp"
#include "option_table.hpp"
#include "policy_options.hpp"

namespace anv1::cli {

/// Every option of `anv1 track`: the head commands' (HeadOptions), the control net's (PolicySettings)
/// and its own.
struct TrackOptions : HeadOptions, PolicySettings, SeedSweep {
  TrackOptions() {
    // ANv2 by default: on tuning seeds 11-12 (sweep 0.25, walk 0.5, sweep 0.5) its champions centred
    // 0.597 of fresh steps on average against ANv1's 0.556 (docs/tracking.md); a folder from before
    // --algo resumes as ANv1 (run_track's OlderConfigs).
    algo = AnvKind::Anv2;
    generations = 30;
    increment_deg = 10.0;  // HeadYaw change per move, and the unit of --speed
  }
  Motion motion = Motion::Sweep;
  double speed = 0.5;              ///< head increments per perceive-act step
  int steps = 30;                  ///< perceive-act steps per episode
  /// Episodes per individual (fitness: centred steps summed). Three: on tuning seeds 11-12 the champions
  /// centred 0.691 of fresh steps with three, 0.599 with one, 0.556 as recurrent nets with three
  /// (docs/tracking.md). config.json records it, so an older folder resumes as it ran.
  int trials = 3;
  int check_episodes = 20;         ///< fresh episodes for summary.json's centred fractions
};

/// The option table of `anv1 track`.
const OptionTable<TrackOptions>& track_table();
/// config.json's settings of a tracking run, as track_table records them.
void to_json(nlohmann::json& j, const TrackOptions& o);
void from_json(const nlohmann::json& j, TrackOptions& o);

/// Checks every value of `o` that needs no robot and no model (ConfigError naming the library field or
/// the flag), without writing anything.
void check_track(const TrackOptions& o);

/// The tracking task of `o` on `threads` simulated heads: what an MPI worker rank evaluates with.
std::unique_ptr<TrackTask> make_track_task(const TrackOptions& o, int threads);

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
nlohmann::json run_track(const TrackOptions& options);

}  // namespace anv1::cli
