#pragma once
/// \file `anv1 lifelong`: one population lives through a schedule of changed worlds without
/// restarting (lifelong_schedule.hpp), against learning each phase from scratch with the same seeds.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "enums.hpp"

namespace anv1::cli {

/// Every option of `anv1 lifelong`.
struct LifelongOptions {
  std::string schedule;          ///< schedule file; empty: the built-in default (default_schedule)
  int seeds = 10;                ///< runs, seeds first_seed .. first_seed + seeds - 1
  std::uint64_t first_seed = 1;
  int pop = 15;
  int hidden = 10;
  int episodes = 5;              ///< perceive-act steps per start
  int converge_count = 7;        ///< a phase is learnt when this many score the maximum
  double increment_deg = 15.0;   ///< HeadYaw change per move, as `anv1 center`'s
  Perception perception = Perception::LocNet;
  std::string model;             ///< LocNet card; empty = the shipped models/locnet.json
  int image_size = 64;
  bool scratch = true;           ///< also learn every phase from scratch (--no-scratch: carried runs only)
  int threads = 0;
  std::string out;
  std::string resume;
  bool quiet = false;
  std::set<std::string> given;   ///< flags given on the command line
};

/// config.json's settings (the schedule itself is kept as schedule.json beside it).
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LifelongOptions, schedule, seeds, first_seed, pop, hidden, episodes,
                                   converge_count, increment_deg, perception, model, image_size, scratch)

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
nlohmann::json run_lifelong(const LifelongOptions& options);

}  // namespace anv1::cli
