#pragma once
/// \file `anv1 center`: the object-centering experiment, as plain library code the CLI and
/// `anv1 reproduce` call.

#include <memory>
#include <nlohmann/json.hpp>

#include "anv1/tasks/center_task.hpp"
#include "head_command.hpp"
#include "head_sweep.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// Every option of `anv1 center`: the head commands' (HeadOptions) and its own.
struct CenterOptions : HeadOptions, SeedSweep {
  StartSide start = StartSide::Left;
  int dof = 1;                     ///< 1: HeadYaw (the paper); 2: HeadYaw and HeadPitch (5 actions, 9 starts)
  int episodes = 5;
  Judge judge = Judge::Auto;
  Reward reward = Reward::Center;
  /// ANv1's mutation magnitude adapted by the 1/5th success rule on the Winner (not the paper's), from
  /// the library's 0.5 within [magnitude_min, magnitude_max], a factor 10 either way by default.
  bool adaptive_magnitude = false;
  double magnitude_min = 0.05;
  double magnitude_max = 5.0;
  // increment_deg 15: about one column of the 47.64 deg view: one move takes the object from the middle
  // of a side column to the middle of the centre column. With dof 2 also the HeadPitch change: the
  // square view's rows span what its columns do, so the same step moves the object about one row.
};

/// The option table of `anv1 center`: registration, --help's ranges, config.json, --resume.
const OptionTable<CenterOptions>& center_table();
/// config.json's settings of a centering run (with "command" and "version" beside), as center_table
/// records them; --resume reads every one back.
void to_json(nlohmann::json& j, const CenterOptions& o);
void from_json(const nlohmann::json& j, CenterOptions& o);

/// Checks every value of `o` that needs no robot and no model (ConfigError naming the library field,
/// or --robot, --converge-count, --increment), without writing anything; run_center does the same first.
void check_center(const CenterOptions& o);

/// The centering task of `o` (validated) on `threads` simulated heads: what an MPI worker rank evaluates
/// rank 0's individuals with.
std::unique_ptr<CenterTask> make_center_task(const CenterOptions& o, int threads);

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
/// Throws ConfigError / UsageError for bad options before anything is written.
nlohmann::json run_center(const CenterOptions& options);

}  // namespace anv1::cli
