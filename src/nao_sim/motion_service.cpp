// The simulated NAO's ALMotion: HeadYaw and HeadPitch through the backend, the NAO's limits.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anv1/core/nao_spec.hpp"
#include "services.hpp"

namespace anv1::nao::sim {

namespace {

using Kind = Type::Kind;

// getLimits' figures that nao_spec does not hold (torques, HeadPitch's speed), as a NAO V5 reports them.
constexpr float kHeadYawMaxTorque = 0.547f;      // N.m
constexpr float kHeadPitchMaxVelocity = 7.19f;   // rad/s
constexpr float kHeadPitchMaxTorque = 1.543f;    // N.m

// Names given as a string or a list of strings.
std::vector<std::string> names_of(const Value& v) {
  std::vector<std::string> out;
  if (v.is_bytes()) {
    out.push_back(v.to_bytes());
  } else if (v.is_sequence()) {
    for (const Value& e : v.items()) out.push_back(e.to_bytes());
  } else {
    throw std::invalid_argument("joint names must be a string or a list of strings, got " + v.type().signature());
  }
  if (out.empty()) throw std::invalid_argument("no joint names given");
  return out;
}

// Joint and chain names, each chain expanded to its joints.
std::vector<std::string> joints(const Value& v) {
  std::vector<std::string> out;
  for (const std::string& n : names_of(v)) {
    if (n == "Head" || n == "Body" || n == "JointActuators") {
      out.push_back("HeadYaw");
      out.push_back("HeadPitch");
    } else if (n == "HeadYaw" || n == "HeadPitch") {
      out.push_back(n);
    } else {
      throw std::invalid_argument("ALMotion: '" + n + "' is not a joint or chain of this robot (HeadYaw, HeadPitch, Head)");
    }
  }
  return out;
}

// Numbers given as one number or a list; one number is repeated for every joint.
std::vector<double> numbers_of(const Value& v, std::size_t n, const char* what) {
  std::vector<double> out;
  if (v.is_number()) {
    out.assign(n, v.to_double());
  } else if (v.is_sequence()) {
    for (const Value& e : v.items()) out.push_back(e.to_double());
  } else {
    throw std::invalid_argument(std::string(what) + " must be a number or a list of numbers");
  }
  if (out.size() != n)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(out.size()) + " values for " +
                                std::to_string(n) + " joints");
  for (double x : out)
    if (!std::isfinite(x)) throw std::invalid_argument(std::string(what) + " must be finite");
  return out;
}

}  // namespace

void add_motion(ServiceTable& table, SimBackend& backend, MotionState& state) {
  SimObject& motion = table.add("ALMotion", kMotionServiceId);
  SimBackend* b = &backend;
  MotionState* st = &state;
  // Ids deliberately unlike libqi's (which numbers alphabetically from 100): clients must look up.
  motion.add(180, "getAngles", "[f]", "(mb)", [b, st](const Args& a) {
    std::vector<float> out;
    for (const std::string& j : joints(a[0])) {
      if (j == "HeadYaw") out.push_back(static_cast<float>(a[1].to_bool() ? b->yaw() : st->yaw_command));
      else out.push_back(static_cast<float>(a[1].to_bool() ? b->pitch() : st->pitch_command));
    }
    return Value::floats(out);
  });
  auto move = [b, st](const Args& a, bool relative) {
    auto js = joints(a[0]);
    auto xs = numbers_of(a[1], js.size(), relative ? "changes" : "angles");
    const double f = a[2].to_double();
    if (!(f > 0.0 && f <= 1.0)) throw std::invalid_argument("fractionMaxSpeed must be in (0, 1], got " + std::to_string(f));
    auto lim = b->yaw_limits();
    for (std::size_t k = 0; k < js.size(); ++k) {
      if (js[k] == "HeadYaw") {
        if (st->yaw_stiffness <= 0.0) continue;  // a joint without stiffness does not move
        st->yaw_command = std::clamp(relative ? b->yaw() + xs[k] : xs[k], lim.first, lim.second);
        b->set_yaw_target(st->yaw_command, f);
      } else if (st->pitch_stiffness > 0.0) {
        st->pitch_command =
            std::clamp(relative ? b->pitch() + xs[k] : xs[k], nao_spec::kHeadPitchMin, nao_spec::kHeadPitchMax);
        b->set_pitch_target(st->pitch_command, f);
      }
    }
    return Value();
  };
  motion.add(181, "setAngles", "v", "(mmf)", [move](const Args& a) { return move(a, false); });
  motion.add(182, "changeAngles", "v", "(mmf)", [move](const Args& a) { return move(a, true); });
  motion.add(183, "setStiffnesses", "v", "(mm)", [st](const Args& a) {
    auto js = joints(a[0]);
    auto xs = numbers_of(a[1], js.size(), "stiffnesses");
    for (std::size_t k = 0; k < js.size(); ++k) {
      const double s = std::clamp(xs[k], 0.0, 1.0);
      (js[k] == "HeadYaw" ? st->yaw_stiffness : st->pitch_stiffness) = s;
    }
    return Value();
  });
  motion.add(184, "getStiffnesses", "[f]", "(m)", [st](const Args& a) {
    std::vector<float> out;
    for (const std::string& j : joints(a[0]))
      out.push_back(static_cast<float>(j == "HeadYaw" ? st->yaw_stiffness : st->pitch_stiffness));
    return Value::floats(out);
  });
  // One row per joint, [min, max, max velocity, max torque], every level in a dynamic, as NAOqi.
  motion.add(185, "getLimits", "m", "(m)", [b](const Args& a) {
    std::vector<Value> rows;
    auto lim = b->yaw_limits();
    for (const std::string& j : joints(a[0])) {
      std::vector<float> r = j == "HeadYaw"
                                 ? std::vector<float>{static_cast<float>(lim.first), static_cast<float>(lim.second),
                                                      static_cast<float>(b->max_yaw_velocity()), kHeadYawMaxTorque}
                                 : std::vector<float>{static_cast<float>(nao_spec::kHeadPitchMin),
                                                      static_cast<float>(nao_spec::kHeadPitchMax), kHeadPitchMaxVelocity,
                                                      kHeadPitchMaxTorque};
      std::vector<Value> dyn;
      for (float x : r) dyn.push_back(Value::dynamic(Value(x)));
      rows.push_back(Value::dynamic(Value::list(Type::of(Kind::Dynamic), std::move(dyn))));
    }
    return Value::list(Type::of(Kind::Dynamic), std::move(rows));
  });
  motion.add(186, "getBodyNames", "[s]", "(s)", [](const Args& a) { return Value::strings(joints(a[0])); });
}

}  // namespace anv1::nao::sim
