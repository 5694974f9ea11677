#pragma once
/// \file The schedule of `anv1 lifelong`: the worlds one population lives through, phase by phase,
/// read from a JSON file a user writes (or the built-in default, the experiment of docs/lifelong.md).
///
/// File format (docs/file_formats.md has the same):
///   {"format": "anv1 lifelong schedule", "version": 1,
///    "phases": [{"name": "paper", "mirror": false, "reverse_yaw": false, "goal": "center",
///                "object": {"shape": "box", "half_size": [0.04, 0.04, 0.04], "rgb": [0.85, 0.12, 0.1],
///                           "texture": "none"},
///                "starts": ["left"], "max_generations": 30, "measures": "adaptation"}, ...]}
/// Every phase gives its world in full: name, mirror, reverse_yaw, goal and object are required
/// ("object": null draws the object of every episode from its reset seed, as `anv1 center` does);
/// starts (default ["left"]), max_generations (default 30) and measures (default "adaptation") may be
/// left out. Unknown keys are
/// refused, so that a misspelt change is not silently ignored.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "anv1/env/head_scene.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/changed_head.hpp"

namespace anv1::cli {

/// What a phase is reported as: how fast the population adapts to a changed map from LocNet's class
/// to the right command, or (the map unchanged) how well perception holds up.
enum class PhaseMeasure { Adaptation, Perception };
const char* phase_measure_name(PhaseMeasure m);

/// One world of the schedule.
struct LifelongPhase {
  std::string name;                  ///< 1..40 of a-z, 0-9, '-' (it names the phase's files)
  WorldChange change;                ///< camera mirrored, yaw motor reversed
  Reward goal = Reward::Center;      ///< where the object should be held: the centre column or the left third
  std::optional<ObjectSpec> object;  ///< the object (its position is the start's); empty: drawn per episode
  /// Where the object starts, one episode each (1..3 of left, center, right, no repeats); the paper's
  /// experiments have one. A start is where the object is, not where it appears: mirrored, a left
  /// start shows it on the right.
  std::vector<StartSide> starts{StartSide::Left};
  int max_generations = 30;          ///< generations the phase may take, 1..1000
  PhaseMeasure measures = PhaseMeasure::Adaptation;
};

/// Limits of a schedule file.
inline constexpr std::size_t kMaxPhases = 50;
inline constexpr std::uint64_t kMaxScheduleBytes = 1 << 20;

/// The experiment's default: the paper's world; the camera mirrored; mirrored with the user's new goal
/// (the left third); the mirror removed, the goal kept; a never-used object (a dark olive sphere, darker
/// than any object LocNet was trained on); the paper's world again. Each phase has one start, chosen so
/// that the cells it shows need other commands than in the phase before (phase 2 shows the object on
/// the left, which now needs Move Right; phase 3 needs Move Left for the right and centre cells and No
/// Movement on the left; phase 4 Move Right for right and centre; phase 6 the paper's map again).
std::vector<LifelongPhase> default_schedule();

/// Parses a schedule's JSON text; `where` names it in errors. Throws UsageError "schedule '<where>':
/// phases[2].goal must be center or left-third, got 'up'" (and the like) for anything malformed.
std::vector<LifelongPhase> parse_schedule(const std::string& text, const std::string& where);
/// Reads and parses a schedule file (UsageError for a missing, unreadable or oversized file, too).
std::vector<LifelongPhase> read_schedule(const std::filesystem::path& path);
/// The schedule as the file format holds it (parse_schedule reads it back to the same phases).
nlohmann::json schedule_json(const std::vector<LifelongPhase>& phases);

}  // namespace anv1::cli
