#pragma once
/// \file `anv1 track`: tracking a moving object (issue 15, part 2; anv1/tasks/track_task.hpp), as plain
/// library code the CLI calls.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "anv1/tasks/track_task.hpp"
#include "enums.hpp"

namespace anv1::cli {

/// Every option of `anv1 track`.
struct TrackOptions {
  std::string robot = "sim";       ///< "sim" or tcp://host:port of `anv1 nao sim` (it moves the object)
  Motion motion = Motion::Sweep;
  double speed = 0.5;              ///< head increments per perceive-act step
  std::uint64_t seed = 1;
  int pop = 15;
  int hidden = 10;
  int steps = 30;                  ///< perceive-act steps per episode
  int trials = 1;                  ///< episodes per individual (fitness: centred steps summed)
  int max_generations = 30;        ///< --generations
  int converge_count = 7;          ///< stop when this many end centred in >= 90% of the steps
  int check_episodes = 20;         ///< fresh episodes for summary.json's centred fractions
  double increment_deg = 10.0;     ///< HeadYaw change per move, and the unit of --speed
  Perception perception = Perception::LocNet;
  std::string model;               ///< LocNet card; empty = the shipped models/locnet.json
  int image_size = 64;             ///< simulator camera, pixels (square)
  int threads = 0;
  std::string out;
  std::string resume;
  bool mpi = false;                ///< --mpi (not in config.json)
  std::string user, token;         ///< the robot's credentials (not in config.json)
  std::set<std::string> given;     ///< flags given on the command line
};

/// config.json's settings of a tracking run; --resume reads them back (--generations, when given,
/// sets the new limit).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrackOptions, robot, motion, speed, seed, pop, hidden, steps, trials, max_generations,
                                   converge_count, check_episodes, increment_deg, perception, model, image_size)

/// Checks every value of `o` that needs no robot and no model (ConfigError naming the library field or
/// the flag), without writing anything.
void check_track(const TrackOptions& o);

/// The tracking task of `o` on `threads` simulated heads: what an MPI worker rank evaluates with.
std::unique_ptr<TrackTask> make_track_task(const TrackOptions& o, int threads);

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
nlohmann::json run_track(const TrackOptions& options);

}  // namespace anv1::cli
