#pragma once
/// \file What `anv1 lifelong` reports: the numbers of each phase over the seeds (carried against
/// scratch), summary.json's phase entries, report.md and the lines for a person.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "lifelong.hpp"
#include "lifelong_schedule.hpp"

namespace anv1::cli {

/// The numbers of one phase over the seeds.
struct PhaseOutcome {
  std::vector<std::optional<int>> carried, scratch;  ///< generations to the stop rule; nullopt: not within the cap
  std::vector<int> carried_used, scratch_used;       ///< generations run (the cap when not converged)
  std::vector<double> carried_perception, scratch_perception;  ///< mean accuracy; -1 when not measured

  /// Adds one seed's run of the phase: `generations` run, whether it converged within `cap`.
  void add(bool scratch_run, int generations, bool converged, int cap, double perception);
};

/// summary.json's "phases": the schedule's phase with its numbers, the medians also in perceive-act
/// steps (a generation of a phase takes `steps_per_start` steps from each of its starts: population x
/// episodes).
nlohmann::json phase_entries(const std::vector<LifelongPhase>& phases, const std::vector<PhaseOutcome>& out,
                             bool scratch, long long steps_per_start);

/// report.md: the table of phases and the per-seed generations.
void write_report(const std::filesystem::path& path, const LifelongOptions& o, const std::vector<LifelongPhase>& phases,
                  const std::vector<PhaseOutcome>& out, const std::vector<std::uint64_t>& seeds);

/// One line per phase for a person (stderr).
void print_phases(const std::vector<LifelongPhase>& phases, const std::vector<PhaseOutcome>& out, std::size_t seeds,
                  bool scratch);

}  // namespace anv1::cli
