#pragma once
/// \file `anv1 lifelong`: one population lives through a schedule of changed worlds without
/// restarting (lifelong_schedule.hpp), against learning each phase from scratch with the same seeds.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "head_command.hpp"
#include "option_table.hpp"

namespace anv1::cli {

/// Every option of `anv1 lifelong`: the head commands' it takes (no robot: the worlds change in the
/// simulator; no --generations: each phase has its cap) and its own.
struct LifelongOptions : HeadOptions {
  // ANv2 by default: carried through the default schedule it converges in 56 of 60 phase runs, ANv1 in
  // 39 (docs/lifelong.md); a folder from before --algo resumes as ANv1 (run_lifelong's OlderConfigs).
  LifelongOptions() { algo = AnvKind::Anv2; }
  std::string schedule;          ///< schedule file; empty: the built-in default (default_schedule)
  int seeds = 10;                ///< runs, seeds first_seed .. first_seed + seeds - 1
  std::uint64_t first_seed = 1;
  int episodes = 5;              ///< perceive-act steps per start
  bool scratch = true;           ///< also learn every phase from scratch (--no-scratch: carried runs only)
};

/// The option table of `anv1 lifelong`.
const OptionTable<LifelongOptions>& lifelong_table();
/// config.json's settings (the schedule itself is kept as schedule.json beside it).
void to_json(nlohmann::json& j, const LifelongOptions& o);
void from_json(const nlohmann::json& j, LifelongOptions& o);

/// Validates, runs (or resumes) and writes the run folder; returns summary.json's content.
nlohmann::json run_lifelong(const LifelongOptions& options);

/// One seed of a lifelong run, as a whole run for an MPI rank ("lifelong-seed"): spec {"options", "seed",
/// "schedule", "threads" (the --threads config.json does not record)}; writes (or continues) the seed's
/// units in `dir`.
void run_lifelong_seed(const nlohmann::json& spec, const std::filesystem::path& dir);

}  // namespace anv1::cli
