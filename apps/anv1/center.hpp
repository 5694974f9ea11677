#pragma once
/// \file `anv1 center`: the object-centering experiment, as plain library code the CLI and
/// `anv1 reproduce` call.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/tasks/center_task.hpp"
#include "enums.hpp"

namespace anv1::cli {

/// Every option of `anv1 center`.
struct CenterOptions {
  std::string robot = "sim";       ///< "sim" or tcp://host:port (a NAO, or `anv1 nao sim`)
  StartSide start = StartSide::Left;
  int dof = 1;                     ///< 1: HeadYaw (the paper); 2: HeadYaw and HeadPitch (5 actions, 9 starts)
  std::uint64_t seed = 1;
  int pop = 15;
  int hidden = 10;
  int episodes = 5;
  int max_generations = 50;
  int converge_count = 7;          ///< stop when this many score the maximum
  double increment_deg = 15.0;       ///< about one column of the 47.64 deg view: one move takes the object from the
                                    ///< middle of a side column to the middle of the centre column. With
                                    ///< dof 2 also the HeadPitch change: the square view's rows span what
                                    ///< its columns do, so the same step moves the object about one row
  Perception perception = Perception::LocNet;
  Judge judge = Judge::Auto;
  Reward reward = Reward::Center;
  std::string model;               ///< LocNet card; empty = the shipped models/locnet.json
  int image_size = 64;             ///< simulator camera, pixels (square)
  /// ANv1's mutation magnitude adapted by the 1/5th success rule on the Winner (not the paper's), from
  /// the library's 0.5 within [magnitude_min, magnitude_max], a factor 10 either way by default.
  bool adaptive_magnitude = false;
  double magnitude_min = 0.05;
  double magnitude_max = 5.0;
  int threads = 0;
  std::string out;
  std::string resume;
  bool quiet = false;              ///< no line on stdout (reproduce collects the summaries)
  bool mpi = false;                ///< --mpi: spread each generation over the MPI job's ranks (not in config.json)
  /// The robot's auth_user and auth_token (NAOqi 2.9, `anv1 nao sim --auth-user`). Not in config.json:
  /// credentials are not stored; --resume takes them from its own command line.
  std::string user, token;
  std::set<std::string> given;     ///< flags given on the command line: with --resume, a setting given is checked
};

/// config.json's settings of a centering run (with "command" and "version" beside); --resume reads
/// every one back, except --max-generations when given, which sets the new limit (config.json records
/// it). Another setting given with --resume must match the recorded one.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(CenterOptions, robot, start, dof, seed, pop, hidden, episodes, max_generations,
                                   converge_count, increment_deg, perception, judge, reward, model, image_size,
                                   adaptive_magnitude, magnitude_min, magnitude_max)

/// Most HeadYaw change per move, degrees: about the camera's 47.64 deg view (square sim images), so that one move
/// cannot carry the object from one side of the view past the other.
inline constexpr double kCenterMaxIncrementDeg = 45.0;

/// ANv1's settings shared by the head commands (center, track, lifelong) at population `pop`: a Royal
/// Family of 4 (the paper's, at population 15), fewer when the population is smaller. Not validated:
/// the caller adds its own settings, then validates.
Anv1Config head_strategy(int pop);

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
