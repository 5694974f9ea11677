// The scene's plain values: shape and texture names, their checks, the random object, its box.
#include "anv1/env/head_scene.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anv1/core/rng.hpp"
#include "anv1/core/angles.hpp"
#include "scene_checks.hpp"

namespace anv1 {

namespace {


void check_rgb(const std::string& field, const std::array<double, 3>& c) {
  for (std::size_t i = 0; i < 3; ++i) require_in(field + "[" + std::to_string(i) + "]", c[i], 0.0, 1.0);
}

}  // namespace

const char* object_shape_name(ObjectShape s) {
  switch (s) {
    case ObjectShape::Box: return "box";
    case ObjectShape::Cylinder: return "cylinder";
    case ObjectShape::Sphere: return "sphere";
    case ObjectShape::Sign: return "sign";
  }
  return "?";
}

ObjectShape parse_object_shape(const std::string& name) {
  for (int i = 0; i < kNumObjectShapes; ++i)
    if (name == object_shape_name(static_cast<ObjectShape>(i))) return static_cast<ObjectShape>(i);
  throw std::invalid_argument("unknown object type '" + name + "' (known: box, cylinder, sphere, sign)");
}

const char* object_texture_name(ObjectTexture t) {
  switch (t) {
    case ObjectTexture::None: return "none";
    case ObjectTexture::Checker: return "checker";
    case ObjectTexture::Gradient: return "gradient";
    case ObjectTexture::Noise: return "noise";
  }
  return "?";
}

ObjectTexture parse_object_texture(const std::string& name) {
  for (int i = 0; i < kNumObjectTextures; ++i)
    if (name == object_texture_name(static_cast<ObjectTexture>(i))) return static_cast<ObjectTexture>(i);
  throw std::invalid_argument("unknown object texture '" + name + "' (known: none, checker, gradient, noise)");
}

const char* surface_texture_name(SurfaceTexture t) {
  static const char* const names[kNumSurfaceTextures] = {"none", "checker", "gradient", "noise", "grid",
                                                         "cross", "wood", "bricks", "blobs", "stripes", "clouds",
                                                         "patches"};
  const int i = static_cast<int>(t);
  return i >= 0 && i < kNumSurfaceTextures ? names[i] : "?";
}

const char* clutter_shape_name(ClutterShape s) {
  switch (s) {
    case ClutterShape::Box: return "box";
    case ClutterShape::Cylinder: return "cylinder";
    case ClutterShape::Capsule: return "capsule";
    case ClutterShape::Ellipsoid: return "ellipsoid";
  }
  return "?";
}

namespace head_detail {

void check_object(const ObjectSpec& o, const std::string& prefix) {
  const int shape = static_cast<int>(o.shape);
  require(shape >= 0 && shape < kNumObjectShapes, prefix + ".shape",
          "a known object type (0 box, 1 cylinder, 2 sphere, 3 sign)", std::to_string(shape));
  const int texture = static_cast<int>(o.texture);
  require(texture >= 0 && texture < kNumObjectTextures, prefix + ".texture",
          "a known texture (0 none, 1 checker, 2 gradient, 3 noise)", std::to_string(texture));
  for (std::size_t i = 0; i < 3; ++i)
    require_in(prefix + ".half_size[" + std::to_string(i) + "]", o.half_size[i], 0.001, 1.0);
  for (std::size_t i = 0; i < 3; ++i) require_finite(prefix + ".position[" + std::to_string(i) + "]", o.position[i]);
  require_finite(prefix + ".yaw", o.yaw);
  check_rgb(prefix + ".rgb", o.rgb);
}

void check_look(const SceneLook& s, const std::string& prefix) {
  check_rgb(prefix + ".backdrop_rgb", s.backdrop_rgb);
  check_rgb(prefix + ".table_rgb", s.table_rgb);
  require_in(prefix + ".light_intensity", s.light_intensity, 0.0, 1.5);
  require_in(prefix + ".ambient", s.ambient, 0.0, 1.0);
  require_finite(prefix + ".light_azimuth", s.light_azimuth);
  require(s.light_elevation > 0.0 && s.light_elevation <= kPi / 2, prefix + ".light_elevation", "in (0, pi/2]",
          format_number(s.light_elevation));
  check_rgb(prefix + ".light_rgb", s.light_rgb);
  auto check_texture = [&](const char* name, SurfaceTexture t) {
    const int i = static_cast<int>(t);
    require(i >= 0 && i < kNumSurfaceTextures, prefix + "." + name, "a known surface texture (0..11)",
            std::to_string(i));
  };
  check_texture("backdrop_texture", s.backdrop_texture);
  check_texture("table_texture", s.table_texture);
  check_texture("floor_texture", s.floor_texture);
  check_rgb(prefix + ".floor_rgb", s.floor_rgb);
  require_in(prefix + ".texture_repeat", s.texture_repeat, 0.25, 8.0);
  require(s.clutter.size() <= static_cast<std::size_t>(kMaxClutter), prefix + ".clutter",
          "at most " + std::to_string(kMaxClutter) + " objects", std::to_string(s.clutter.size()));
  for (std::size_t k = 0; k < s.clutter.size(); ++k) {
    const ClutterSpec& c = s.clutter[k];
    const std::string f = prefix + ".clutter[" + std::to_string(k) + "]";
    const int shape = static_cast<int>(c.shape);
    require(shape >= 0 && shape < kNumClutterShapes, f + ".shape", "a known clutter shape (0..3)",
            std::to_string(shape));
    for (std::size_t i = 0; i < 3; ++i)
      require_in(f + ".half_size[" + std::to_string(i) + "]", c.half_size[i], 0.005, 1.0);
    for (std::size_t i = 0; i < 3; ++i) require_finite(f + ".position[" + std::to_string(i) + "]", c.position[i]);
    require_finite(f + ".yaw", c.yaw);
    check_rgb(f + ".rgb", c.rgb);
  }
  auto check_photo = [&](const char* name, const std::shared_ptr<const Image>& p) {
    if (!p) return;
    const bool ok = p->width == kPhotoTextureSide && p->height == kPhotoTextureSide && p->channels == 3 &&
                    p->data.size() == static_cast<std::size_t>(kPhotoTextureSide) * kPhotoTextureSide * 3;
    require(ok, prefix + ".photos." + name,
            "a " + std::to_string(kPhotoTextureSide) + "x" + std::to_string(kPhotoTextureSide) + " RGB image",
            std::to_string(p->width) + "x" + std::to_string(p->height) + "x" + std::to_string(p->channels));
  };
  check_photo("backdrop", s.photos.backdrop);
  check_photo("table", s.photos.table);
  check_photo("floor", s.photos.floor);
  check_photo("object", s.photos.object);
}

}  // namespace head_detail

void ObjectSpec::validate() const { head_detail::check_object(*this, "ObjectSpec"); }

void SceneLook::validate() const { head_detail::check_look(*this, "SceneLook"); }

ObjectSpec random_object(std::uint64_t seed) {
  Rng rng(derive_seed(seed, {0x0b1ec7}));
  ObjectSpec o;
  o.shape = static_cast<ObjectShape>(rng.below(kNumObjectShapes));
  const double a = rng.uniform(0.025, 0.065);
  switch (o.shape) {
    case ObjectShape::Box: o.half_size = {a, rng.uniform(0.6, 1.4) * a, rng.uniform(0.6, 1.4) * a}; break;
    case ObjectShape::Cylinder: o.half_size = {a, a, rng.uniform(0.8, 1.6) * a}; break;
    case ObjectShape::Sphere: o.half_size = {a, a, a}; break;
    case ObjectShape::Sign: o.half_size = {0.004, rng.uniform(1.0, 1.6) * a, rng.uniform(0.8, 1.4) * a}; break;
  }
  // Saturated colours in a random hue (HSV), so the object stands out of a plain backdrop.
  const double h = rng.uniform(0.0, 6.0), s = rng.uniform(0.55, 1.0), v = rng.uniform(0.45, 1.0);
  const double c = v * s, x = c * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0)), m = v - c;
  std::array<double, 3> rgb{};
  switch (static_cast<int>(h)) {
    case 0: rgb = {c, x, 0}; break;
    case 1: rgb = {x, c, 0}; break;
    case 2: rgb = {0, c, x}; break;
    case 3: rgb = {0, x, c}; break;
    case 4: rgb = {x, 0, c}; break;
    default: rgb = {c, 0, x}; break;
  }
  for (auto& ch : rgb) ch = std::clamp(ch + m, 0.0, 1.0);
  o.rgb = rgb;
  o.texture = rng.bernoulli(0.5) ? ObjectTexture::None
                                 : static_cast<ObjectTexture>(1 + rng.below(kNumObjectTextures - 1));
  o.yaw = rng.uniform(-kPi, kPi);
  return o;
}

std::array<double, 3> object_box_half_size(const ObjectSpec& o) {
  std::array<double, 3> h = o.half_size;
  if (o.shape == ObjectShape::Cylinder) h[1] = h[0];
  if (o.shape == ObjectShape::Sphere) h[1] = h[2] = h[0];
  return h;
}

std::array<std::array<double, 3>, 8> object_box_corners(const ObjectSpec& o) {
  const std::array<double, 3> h = object_box_half_size(o);
  const double cs = std::cos(o.yaw), sn = std::sin(o.yaw);
  std::array<std::array<double, 3>, 8> corners{};
  for (int k = 0; k < 8; ++k) {
    const double lx = (k & 1 ? 1 : -1) * h[0], ly = (k & 2 ? 1 : -1) * h[1], lz = (k & 4 ? 1 : -1) * h[2];
    corners[static_cast<std::size_t>(k)] = {o.position[0] + cs * lx - sn * ly, o.position[1] + sn * lx + cs * ly,
                                            o.position[2] + lz};
  }
  return corners;
}

}  // namespace anv1
