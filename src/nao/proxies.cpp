// ALMotion and ALVideoDevice proxies.
#include "anv1/nao/proxies.hpp"

#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

namespace {

// NAOqi takes angles and stiffnesses as [f]; the proxies' interface is in double.
Value float_list(const std::vector<double>& xs) { return Value::floats(std::vector<float>(xs.begin(), xs.end())); }

void check_same_size(std::size_t names, std::size_t values, const char* what) {
  if (names != values)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(names) + " names but " +
                                std::to_string(values) + " values");
}

void check_fraction(double f) {
  if (!(f > 0.0 && f <= 1.0))
    throw std::invalid_argument("fractionMaxSpeed must be in (0, 1], got " + std::to_string(f));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Motion

Motion::Motion(Session& s) : object_(s.object("ALMotion")) {}
Motion::Motion(RemoteObject o) : object_(std::move(o)) {}

std::vector<double> Motion::get_angles(const std::vector<std::string>& names, bool use_sensors) {
  Value r = object_.call("getAngles", {Value::strings(names), Value(use_sensors)});
  std::vector<double> out;
  for (const Value& x : r.items()) out.push_back(x.to_double());
  if (out.size() != names.size())
    throw ProtocolError("ALMotion.getAngles returned " + std::to_string(out.size()) + " angles for " +
                        std::to_string(names.size()) + " names");
  return out;
}

double Motion::get_angle(const std::string& name, bool use_sensors) { return get_angles({name}, use_sensors).at(0); }

void Motion::set_angles(const std::vector<std::string>& names, const std::vector<double>& angles, double f) {
  check_same_size(names.size(), angles.size(), "setAngles");
  check_fraction(f);
  object_.call("setAngles", {Value::strings(names), float_list(angles), Value(static_cast<float>(f))});
}

void Motion::change_angles(const std::vector<std::string>& names, const std::vector<double>& changes, double f) {
  check_same_size(names.size(), changes.size(), "changeAngles");
  check_fraction(f);
  object_.call("changeAngles", {Value::strings(names), float_list(changes), Value(static_cast<float>(f))});
}

void Motion::set_stiffnesses(const std::vector<std::string>& names, const std::vector<double>& s) {
  check_same_size(names.size(), s.size(), "setStiffnesses");
  for (double x : s)
    if (!(x >= 0.0 && x <= 1.0)) throw std::invalid_argument("stiffness must be in [0, 1], got " + std::to_string(x));
  object_.call("setStiffnesses", {Value::strings(names), float_list(s)});
}

std::vector<JointLimits> Motion::get_limits(const std::string& name) {
  Value r = object_.call("getLimits", {Value(name)});
  std::vector<JointLimits> out;
  for (const Value& j : r.items()) {
    const auto& f = j.items();
    if (f.size() < 2) throw ProtocolError("ALMotion.getLimits: a joint entry with " + std::to_string(f.size()) + " numbers");
    JointLimits l;
    l.min = f[0].to_double();
    l.max = f[1].to_double();
    if (f.size() > 2) l.max_velocity = f[2].to_double();
    if (f.size() > 3) l.max_torque = f[3].to_double();
    if (!(l.min <= l.max)) throw ProtocolError("ALMotion.getLimits: min above max");
    out.push_back(l);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// VideoDevice

VideoDevice::VideoDevice(Session& s) : object_(s.object("ALVideoDevice")) {}
VideoDevice::VideoDevice(RemoteObject o) : object_(std::move(o)) {}

std::string VideoDevice::subscribe_camera(const CameraSettings& c) {
  c.validate();
  Value r = object_.call("subscribeCamera",
                         {Value(c.name), Value(c.camera), Value(static_cast<std::int32_t>(c.resolution)),
                          Value(static_cast<std::int32_t>(c.color_space)), Value(c.fps)});
  if (!r.is_bytes() || r.to_bytes().empty())
    throw ProtocolError("ALVideoDevice.subscribeCamera returned no handle: " + r.to_text());
  return r.to_bytes();
}

Image VideoDevice::get_image_remote(const std::string& handle) {
  Value r = object_.call("getImageRemote", {Value(handle)});
  if (r.is_void() || !r.is_sequence())
    throw RemoteError("ALVideoDevice.getImageRemote('" + handle + "') returned no image: " + r.to_text());
  return image_from_alimage(r);
}

void VideoDevice::unsubscribe(const std::string& handle, bool cancellable) {
  object_.call("unsubscribe", {Value(handle)}, cancellable);
}

CameraSubscription::CameraSubscription(VideoDevice& video, const CameraSettings& settings)
    : video_(&video), handle_(video.subscribe_camera(settings)), active_(true) {}

CameraSubscription::~CameraSubscription() {
  try {
    release();
  } catch (...) {
    // Nothing to report to from a destructor. A subscription left behind may stay on the robot until
    // unsubscribed (`anv1 nao sim` keeps it and counts it in subscribers_left).
  }
}

Image CameraSubscription::frame() {
  if (!active_) throw std::logic_error("CameraSubscription::frame after release");
  return video_->get_image_remote(handle_);
}

void CameraSubscription::release() {
  if (!active_) return;
  active_ = false;
  video_->unsubscribe(handle_, /*cancellable=*/false);
}

}  // namespace anv1::nao
