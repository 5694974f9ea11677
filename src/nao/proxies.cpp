// ALMotion and ALVideoDevice proxies, and the ALImage <-> Image conversions.
#include "anv1/nao/proxies.hpp"

#include <algorithm>
#include <cmath>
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

std::uint8_t clamp_byte(double x) { return static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L)); }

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
// Images

std::pair<int, int> resolution_size(int r) {
  switch (r) {
    case 8: return {40, 30};
    case 7: return {80, 60};
    case 0: return {160, 120};
    case 1: return {320, 240};
    case 2: return {640, 480};
    default:
      throw std::invalid_argument("camera resolution must be 8 (40x30), 7 (80x60), 0 (160x120), 1 (320x240) or "
                                  "2 (640x480), got " + std::to_string(r));
  }
}

void CameraSettings::validate() const {
  if (name.empty()) throw std::invalid_argument("CameraSettings.name must not be empty");
  if (camera < 0 || camera > 1) throw std::invalid_argument("CameraSettings.camera must be 0 or 1, got " + std::to_string(camera));
  (void)resolution_size(resolution);
  if (color_space != 0 && color_space != 9 && color_space != 11 && color_space != 13)
    throw std::invalid_argument("CameraSettings.color_space must be 0 (Y), 9 (YUV422), 11 (RGB) or 13 (BGR), got " +
                                std::to_string(color_space));
  if (fps < 1 || fps > 30) throw std::invalid_argument("CameraSettings.fps must be in 1..30, got " + std::to_string(fps));
}

Image image_from_alimage(const Value& v) {
  const auto& f = v.items();
  if (f.size() < 7) throw ProtocolError("ALImage with " + std::to_string(f.size()) + " fields, expected >= 7");
  const std::int64_t w = f[0].to_int(), h = f[1].to_int(), layers = f[2].to_int(), cs = f[3].to_int();
  const std::string& px = f[6].to_bytes();
  if (w < 1 || h < 1 || w > 8192 || h > 8192)
    throw ProtocolError("ALImage of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (layers < 1 || layers > 4 || px.size() != n * static_cast<std::size_t>(layers))
    throw ProtocolError("ALImage " + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(layers) +
                        " carries " + std::to_string(px.size()) + " bytes");
  Image img(static_cast<int>(w), static_cast<int>(h), 3);
  const auto* s = reinterpret_cast<const std::uint8_t*>(px.data());
  std::uint8_t* d = img.data.data();
  if ((cs == 11 || cs == 13) && layers == 3) {
    for (std::size_t k = 0; k < n; ++k) {
      d[3 * k + 0] = s[3 * k + (cs == 11 ? 0 : 2)];
      d[3 * k + 1] = s[3 * k + 1];
      d[3 * k + 2] = s[3 * k + (cs == 11 ? 2 : 0)];
    }
  } else if (cs == 9 && layers == 2) {
    if (w % 2 != 0) throw ProtocolError("YUV422 image of odd width " + std::to_string(w));
    for (std::size_t k = 0; k < n; k += 2) {  // Y0 U Y1 V per pixel pair (YUYV)
      const double u = s[2 * k + 1] - 128.0, vv = s[2 * k + 3] - 128.0;
      for (int j = 0; j < 2; ++j) {
        const double y = s[2 * k + 2 * j];
        d[3 * (k + j) + 0] = clamp_byte(y + 1.402 * vv);
        d[3 * (k + j) + 1] = clamp_byte(y - 0.344136 * u - 0.714136 * vv);
        d[3 * (k + j) + 2] = clamp_byte(y + 1.772 * u);
      }
    }
  } else if (cs == 0 && layers == 1) {
    for (std::size_t k = 0; k < n; ++k) d[3 * k] = d[3 * k + 1] = d[3 * k + 2] = s[k];
  } else {
    throw ProtocolError("ALImage colour space " + std::to_string(cs) + " with " + std::to_string(layers) +
                        " layers is not supported (RGB 11, BGR 13, YUV422 9, Y 0)");
  }
  return img;
}

std::string pack_image(const Image& rgb, int cs, int& layers) {
  if (rgb.channels != 3) throw std::invalid_argument("pack_image: expected an RGB image");
  const std::size_t n = static_cast<std::size_t>(rgb.width) * rgb.height;
  const std::uint8_t* s = rgb.data.data();
  std::string out;
  if (cs == 11 || cs == 13) {
    layers = 3;
    out.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      out[3 * k + 0] = static_cast<char>(s[3 * k + (cs == 11 ? 0 : 2)]);
      out[3 * k + 1] = static_cast<char>(s[3 * k + 1]);
      out[3 * k + 2] = static_cast<char>(s[3 * k + (cs == 11 ? 2 : 0)]);
    }
    return out;
  }
  auto luma = [&](std::size_t k) { return 0.299 * s[3 * k] + 0.587 * s[3 * k + 1] + 0.114 * s[3 * k + 2]; };
  if (cs == 0) {
    layers = 1;
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<char>(clamp_byte(luma(k)));
    return out;
  }
  if (cs == 9) {
    if (rgb.width % 2 != 0) throw std::invalid_argument("pack_image: YUV422 needs an even width");
    layers = 2;
    out.resize(2 * n);
    for (std::size_t k = 0; k < n; k += 2) {
      double b = (s[3 * k + 2] + s[3 * k + 5]) / 2.0, r = (s[3 * k] + s[3 * k + 3]) / 2.0;
      double y0 = luma(k), y1 = luma(k + 1), ya = (y0 + y1) / 2.0;
      out[2 * k + 0] = static_cast<char>(clamp_byte(y0));
      out[2 * k + 1] = static_cast<char>(clamp_byte(128.0 + (b - ya) / 1.772));
      out[2 * k + 2] = static_cast<char>(clamp_byte(y1));
      out[2 * k + 3] = static_cast<char>(clamp_byte(128.0 + (r - ya) / 1.402));
    }
    return out;
  }
  throw std::invalid_argument("pack_image: colour space must be 0, 9, 11 or 13, got " + std::to_string(cs));
}

// ---------------------------------------------------------------------------------------------
// VideoDevice

VideoDevice::VideoDevice(Session& s) : object_(s.object("ALVideoDevice")) {}
VideoDevice::VideoDevice(RemoteObject o) : object_(std::move(o)) {}

std::string VideoDevice::subscribe_camera(const CameraSettings& c) {
  c.validate();
  Value r = object_.call("subscribeCamera",
                         {Value(c.name), Value(c.camera), Value(c.resolution), Value(c.color_space), Value(c.fps)});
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
    // Nothing to report to from a destructor; the robot drops subscriptions of closed connections.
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
