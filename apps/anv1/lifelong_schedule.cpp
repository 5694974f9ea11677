// The lifelong schedule: its default, its JSON file format, and the checks that name the bad field.
#include "lifelong_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "anv1/core/files.hpp"
#include "anv1/core/json_text.hpp"
#include "cli.hpp"

namespace anv1::cli {

namespace {

using json = nlohmann::json;

constexpr const char* kFormat = "anv1 lifelong schedule";
constexpr int kVersion = 1;

// A value quoted in a message: one short line, whatever the file holds.
std::string shown(const json& j) { return clip_for_message(j.dump()); }

// Reading one schedule: every failure is one line naming the file and the field.
struct Reader {
  std::string where;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw UsageError("schedule '" + where + "': " + field + " " + what);
  }

  void only_keys(const json& j, const std::string& field, const std::set<std::string>& allowed) const {
    for (const auto& item : j.items())
      if (!allowed.count(item.key())) fail(field, "has an unknown key '" + clip_for_message(item.key()) + "'");
  }

  const json& need(const json& j, const std::string& field, const std::string& key) const {
    if (!j.contains(key)) fail(field, "needs '" + key + "' (every phase gives its world in full)");
    return j.at(key);
  }

  bool boolean(const json& j, const std::string& field) const {
    if (!j.is_boolean()) fail(field, "must be true or false, got " + shown(j));
    return j.get<bool>();
  }

  std::string text(const json& j, const std::string& field) const {
    if (!j.is_string()) fail(field, "must be a string, got " + shown(j));
    return j.get<std::string>();
  }

  int integer(const json& j, const std::string& field, int lo, int hi) const {
    if (!j.is_number_integer() || j.get<long long>() < lo || j.get<long long>() > hi)
      fail(field, "must be a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + shown(j));
    return static_cast<int>(j.get<long long>());
  }

  std::array<double, 3> triple(const json& j, const std::string& field) const {
    if (!j.is_array() || j.size() != 3) fail(field, "must be a list of 3 numbers, got " + shown(j));
    std::array<double, 3> v{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
        fail(field, "must be a list of 3 numbers, got " + shown(j));
      v[i] = j[i].get<double>();
    }
    return v;
  }

  ObjectSpec object(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, "must be an object {shape, half_size, rgb, texture} or null, got " + shown(j));
    only_keys(j, field, {"shape", "half_size", "rgb", "texture"});
    ObjectSpec o;
    try {
      o.shape = parse_object_shape(text(need(j, field, "shape"), field + ".shape"));
      o.texture = parse_object_texture(text(need(j, field, "texture"), field + ".texture"));
    } catch (const std::invalid_argument& e) {
      fail(field, e.what());
    }
    o.half_size = triple(need(j, field, "half_size"), field + ".half_size");
    o.rgb = triple(need(j, field, "rgb"), field + ".rgb");
    try {
      o.validate();
    } catch (const ConfigError& e) {
      fail(field, std::string("is not a valid object: ") + e.what());
    }
    return o;
  }

  LifelongPhase phase(const json& j, const std::string& field) const {
    if (!j.is_object()) fail(field, "must be an object, got " + shown(j));
    only_keys(j, field, {"name", "mirror", "reverse_yaw", "goal", "object", "starts", "max_generations", "measures"});
    LifelongPhase p;
    p.name = text(need(j, field, "name"), field + ".name");
    bool ok = !p.name.empty() && p.name.size() <= 40;
    for (char c : p.name) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-');
    if (!ok) fail(field + ".name", "must be 1..40 of a-z, 0-9 and '-', got '" + clip_for_message(p.name) + "'");
    p.change.mirror = boolean(need(j, field, "mirror"), field + ".mirror");
    p.change.reverse_yaw = boolean(need(j, field, "reverse_yaw"), field + ".reverse_yaw");
    const std::string goal = text(need(j, field, "goal"), field + ".goal");
    try {
      p.goal = parse_reward(goal);
    } catch (const std::invalid_argument&) {
      fail(field + ".goal", "must be center or left-third, got '" + clip_for_message(goal) + "'");
    }
    const json& obj = need(j, field, "object");
    if (!obj.is_null()) p.object = object(obj, field + ".object");
    if (j.contains("starts")) {
      const json& st = j.at("starts");
      const std::string f = field + ".starts";
      if (!st.is_array() || st.empty() || st.size() > 3) fail(f, "must be a list of 1..3 of left, center, right");
      p.starts.clear();
      for (const json& x : st) {
        const std::string name = text(x, f);
        StartSide side{};
        try {
          side = parse_start_side(name);
        } catch (const std::invalid_argument&) {
          side = StartSide::TopLeft;  // refused below
        }
        if (!is_middle_row(side)) fail(f, "must hold left, center or right (a 1-DOF head), got '" + clip_for_message(name) + "'");
        if (std::find(p.starts.begin(), p.starts.end(), side) != p.starts.end()) fail(f, "repeats '" + name + "'");
        p.starts.push_back(side);
      }
    }
    if (j.contains("max_generations")) p.max_generations = integer(j.at("max_generations"), field + ".max_generations", 1, 1000);
    if (j.contains("measures")) {
      const std::string m = text(j.at("measures"), field + ".measures");
      if (m == "adaptation") p.measures = PhaseMeasure::Adaptation;
      else if (m == "perception") p.measures = PhaseMeasure::Perception;
      else fail(field + ".measures", "must be adaptation or perception, got '" + clip_for_message(m) + "'");
    }
    return p;
  }
};

json object_json(const ObjectSpec& o) {
  return {{"shape", object_shape_name(o.shape)},
          {"half_size", o.half_size},
          {"rgb", o.rgb},
          {"texture", object_texture_name(o.texture)}};
}

}  // namespace

const char* phase_measure_name(PhaseMeasure m) { return m == PhaseMeasure::Perception ? "perception" : "adaptation"; }

std::vector<LifelongPhase> default_schedule() {
  ObjectSpec red_box;  // the library's default object: a 8 cm red box, like the paper's one object
  red_box.shape = ObjectShape::Box;
  red_box.half_size = {0.04, 0.04, 0.04};
  red_box.rgb = {0.85, 0.12, 0.10};
  // A sphere (no phase before uses one) in dark olive: HSV value 0.30 and saturation 0.6, below the
  // value 0.45 every training object of LocNet has (random_object draws v in [0.45, 1]).
  ObjectSpec olive_sphere;
  olive_sphere.shape = ObjectShape::Sphere;
  olive_sphere.half_size = {0.045, 0.045, 0.045};
  olive_sphere.rgb = {0.30, 0.28, 0.12};
  auto phase = [](std::string name, bool mirror, Reward goal, ObjectSpec object, StartSide start, PhaseMeasure m) {
    LifelongPhase p;
    p.name = std::move(name);
    p.change.mirror = mirror;
    p.goal = goal;
    p.object = object;
    p.starts = {start};
    p.measures = m;
    return p;
  };
  // What each start shows and needs (s = the object's side of the head; the view flips when mirrored):
  // 1 s left, seen left: Move Left, then No Movement at the centre.
  // 2 s right, seen left (mirrored): Move Right, then No Movement.
  // 3 s left, seen right (mirrored), goal the left third: Move Left twice (right, centre), then hold.
  // 4 s right, seen right, goal the left third: Move Right twice (right, centre), then hold.
  // 5 as 4 with the new object. 6 as 1.
  return {phase("paper", false, Reward::Center, red_box, StartSide::Left, PhaseMeasure::Adaptation),
          phase("mirrored", true, Reward::Center, red_box, StartSide::Right, PhaseMeasure::Adaptation),
          phase("mirrored-left-third", true, Reward::LeftThird, red_box, StartSide::Left, PhaseMeasure::Adaptation),
          phase("left-third", false, Reward::LeftThird, red_box, StartSide::Right, PhaseMeasure::Adaptation),
          phase("new-object", false, Reward::LeftThird, olive_sphere, StartSide::Right, PhaseMeasure::Perception),
          phase("paper-again", false, Reward::Center, red_box, StartSide::Left, PhaseMeasure::Adaptation)};
}

std::vector<LifelongPhase> parse_schedule(const std::string& text, const std::string& where) {
  const Reader r{where};
  const std::string too_deep = json_depth_problem(text);
  if (!too_deep.empty()) throw UsageError("schedule '" + where + "': " + too_deep);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw UsageError("schedule '" + where + "': not valid JSON: " + e.what());
  }
  if (!j.is_object()) r.fail("the file", "must hold a JSON object");
  r.only_keys(j, "the file", {"format", "version", "phases"});
  if (r.text(r.need(j, "the file", "format"), "format") != kFormat)
    r.fail("format", std::string("must be '") + kFormat + "', got " + shown(j.at("format")));
  r.integer(r.need(j, "the file", "version"), "version", kVersion, kVersion);
  const json& phases = r.need(j, "the file", "phases");
  if (!phases.is_array() || phases.empty() || phases.size() > kMaxPhases)
    r.fail("phases", "must be a list of 1.." + std::to_string(kMaxPhases) + " phases");
  std::vector<LifelongPhase> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string field = "phases[" + std::to_string(i) + "]";
    out.push_back(r.phase(phases[i], field));
    if (!names.insert(out.back().name).second) r.fail(field + ".name", "repeats the name '" + out.back().name + "'");
  }
  return out;
}

std::vector<LifelongPhase> read_schedule(const std::filesystem::path& path) {
  std::string text;
  try {
    text = read_file(path, kMaxScheduleBytes);
  } catch (const FileError& e) {
    throw UsageError("--schedule " + std::string(e.what()));
  }
  return parse_schedule(text, path.string());
}

nlohmann::json schedule_json(const std::vector<LifelongPhase>& phases) {
  json list = json::array();
  for (const LifelongPhase& p : phases) {
    json starts = json::array();
    for (StartSide s : p.starts) starts.push_back(start_side_name(s));
    list.push_back({{"name", p.name},
                    {"mirror", p.change.mirror},
                    {"reverse_yaw", p.change.reverse_yaw},
                    {"goal", reward_name(p.goal)},
                    {"object", p.object ? object_json(*p.object) : json(nullptr)},
                    {"starts", starts},
                    {"max_generations", p.max_generations},
                    {"measures", phase_measure_name(p.measures)}});
  }
  return {{"format", kFormat}, {"version", kVersion}, {"phases", list}};
}

}  // namespace anv1::cli
