#pragma once
/// \file The enums the options structs hold, by name. One table per enum, NLOHMANN_JSON_SERIALIZE_ENUM
/// (the names config.json records, from the library's own name functions where it has them), and
/// EnumNames<E>::values (every enumerator, in the order --help lists them). add_enum_option reads the
/// user's string into the enum through the same table, once, at the command line.

#include <CLI/CLI.hpp>

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "anv1/core/head_robot.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/evolve/operators.hpp"
#include "anv1/tasks/center_task.hpp"
#include "anv1/tasks/object_motion.hpp"

namespace anv1 {

// An unknown name reads as the table's first entry (nlohmann's rule): cli::resumed_options refuses it.
NLOHMANN_JSON_SERIALIZE_ENUM(StartSide, {{StartSide::Left, start_side_name(StartSide::Left)},
                                         {StartSide::Center, start_side_name(StartSide::Center)},
                                         {StartSide::Right, start_side_name(StartSide::Right)},
                                         {StartSide::TopLeft, start_side_name(StartSide::TopLeft)},
                                         {StartSide::Top, start_side_name(StartSide::Top)},
                                         {StartSide::TopRight, start_side_name(StartSide::TopRight)},
                                         {StartSide::BottomLeft, start_side_name(StartSide::BottomLeft)},
                                         {StartSide::Bottom, start_side_name(StartSide::Bottom)},
                                         {StartSide::BottomRight, start_side_name(StartSide::BottomRight)}})
NLOHMANN_JSON_SERIALIZE_ENUM(Perception, {{Perception::LocNet, perception_name(Perception::LocNet)},
                                          {Perception::Oracle, perception_name(Perception::Oracle)}})
NLOHMANN_JSON_SERIALIZE_ENUM(Judge, {{Judge::Auto, judge_name(Judge::Auto)},
                                     {Judge::Perceived, judge_name(Judge::Perceived)},
                                     {Judge::Truth, judge_name(Judge::Truth)},
                                     {Judge::Effect, judge_name(Judge::Effect)}})
NLOHMANN_JSON_SERIALIZE_ENUM(Reward, {{Reward::Center, reward_name(Reward::Center)},
                                      {Reward::LeftThird, reward_name(Reward::LeftThird)}})
NLOHMANN_JSON_SERIALIZE_ENUM(Motion, {{Motion::Sweep, motion_name(Motion::Sweep)},
                                      {Motion::Sine, motion_name(Motion::Sine)},
                                      {Motion::Walk, motion_name(Motion::Walk)}})
// The baseline's crossover: "aliased" is the original code as written.
NLOHMANN_JSON_SERIALIZE_ENUM(LayerSwapMode, {{LayerSwapMode::Aliased, "aliased"}, {LayerSwapMode::Intended, "intended"}})

}  // namespace anv1

namespace anv1::cli {

/// Which evolution strategy a Flappy run uses.
enum class StrategyKind {
  Anv1,   ///< Anv1Strategy (the paper's algorithm)
  Anv2,   ///< Anv2Strategy (ANv1 that keeps searching)
  Batchu  ///< BatchuStrategy (the Batchu 2017 baseline)
};
NLOHMANN_JSON_SERIALIZE_ENUM(StrategyKind, {{StrategyKind::Anv1, "anv1"},
                                            {StrategyKind::Anv2, "anv2"},
                                            {StrategyKind::Batchu, "batchu"}})

/// Which ANv a command runs where the baseline is no choice (the head commands, compare's ANv side).
enum class AnvKind {
  Anv1,  ///< the paper's
  Anv2   ///< ANv1 that keeps searching
};
NLOHMANN_JSON_SERIALIZE_ENUM(AnvKind, {{AnvKind::Anv1, "anv1"}, {AnvKind::Anv2, "anv2"}})

/// Which control net a command evolves (policy_options.hpp).
enum class PolicyKind {
  Feedforward,  ///< answers each step from that step's input alone
  Recurrent     ///< an Elman net: its first hidden layer's last values feed back
};
NLOHMANN_JSON_SERIALIZE_ENUM(PolicyKind, {{PolicyKind::Feedforward, "feedforward"}, {PolicyKind::Recurrent, "recurrent"}})

/// Every enumerator of E, in the order --help lists them; specialised for each enum an option holds.
template <class E>
struct EnumNames;
template <>
struct EnumNames<StartSide> {
  // The paper's middle row first (a 1-DOF run's starts), then the 2-DOF rows.
  static constexpr StartSide values[] = {StartSide::Left,     StartSide::Center, StartSide::Right,
                                         StartSide::TopLeft,  StartSide::Top,    StartSide::TopRight,
                                         StartSide::BottomLeft, StartSide::Bottom, StartSide::BottomRight};
};
template <>
struct EnumNames<Perception> {
  static constexpr Perception values[] = {Perception::LocNet, Perception::Oracle};
};
template <>
struct EnumNames<Motion> {
  static constexpr Motion values[] = {Motion::Sine, Motion::Walk, Motion::Sweep};
};
template <>
struct EnumNames<Judge> {
  static constexpr Judge values[] = {Judge::Auto, Judge::Perceived, Judge::Truth, Judge::Effect};
};
template <>
struct EnumNames<Reward> {
  static constexpr Reward values[] = {Reward::Center, Reward::LeftThird};
};
template <>
struct EnumNames<LayerSwapMode> {
  static constexpr LayerSwapMode values[] = {LayerSwapMode::Intended, LayerSwapMode::Aliased};
};
template <>
struct EnumNames<StrategyKind> {
  static constexpr StrategyKind values[] = {StrategyKind::Anv1, StrategyKind::Anv2, StrategyKind::Batchu};
};
template <>
struct EnumNames<AnvKind> {
  static constexpr AnvKind values[] = {AnvKind::Anv1, AnvKind::Anv2};
};
template <>
struct EnumNames<PolicyKind> {
  static constexpr PolicyKind values[] = {PolicyKind::Feedforward, PolicyKind::Recurrent};
};

/// The name of `value`, as config.json records it ("left", "locnet", ...).
template <class E>
std::string name_of(E value) {
  return nlohmann::json(value).template get<std::string>();
}

/// Adds option `flag` bound to the enum `value`, whose names the user gives ("--start left"). Help shows
/// TEXT:{name,...}=default, as for a string option; a name outside the table fails the parse with a
/// ConfigError: "--start must be one of left, center, right, got 'up'" (exit 2).
template <class E>
CLI::Option* add_enum_option(CLI::App& app, const std::string& flag, E& value, const std::string& help) {
  std::vector<std::string> names;
  for (E v : EnumNames<E>::values) names.push_back(name_of(v));
  std::string braces, listed;
  for (std::size_t i = 0; i < names.size(); ++i) {
    braces += (i ? "," : "") + names[i];
    listed += (i ? ", " : "") + names[i];
  }
  CLI::Validator by_name(
      [flag, names, listed](std::string& input) {
        for (std::size_t i = 0; i < names.size(); ++i)
          if (input == names[i]) {
            // CLI11 then reads the enum from its underlying integer.
            input = std::to_string(static_cast<long long>(EnumNames<E>::values[i]));
            return std::string();
          }
        throw ConfigError(flag, "one of " + listed, "'" + input + "'");
      },
      "{" + braces + "}");
  return app.add_option(flag, value, help)->type_name("TEXT")->transform(by_name)->default_str(name_of(value));
}

}  // namespace anv1::cli
