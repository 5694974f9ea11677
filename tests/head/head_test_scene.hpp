#pragma once
// The head-world tests' shared scene and probes: a small MJCF with every name the library binds, a
// config for it, a red box, and the object's pixels found by rendering with and without it.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "anv1/core/binary.hpp"
#include "anv1/core/nao_spec.hpp"
#include "anv1/env/head_world.hpp"

namespace head_test {

using anv1::Cell;
using anv1::HeadCommand;
using anv1::HeadWorld;
using anv1::HeadWorldConfig;
using anv1::Image;
using anv1::ObjectShape;
using anv1::ObjectSpec;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kYawMax = anv1::nao_spec::kHeadYawMax;  // the default command clamp

// A small scene with everything the library looks up: head on two hinges, camera, object, a table
// and one wall. The camera sits at (0, 0, 0.5) looking along +x.
inline const char* const kSmallMjcf = R"(
<mujoco model="small">
  <compiler angle="radian"/>
  <option timestep="0.002"/>
  <statistic extent="2" center="0.5 0 0.5"/>
  <visual><map znear="0.01" zfar="20"/></visual>
  <asset>
    <texture name="tex_checker" type="cube" builtin="checker" width="16" height="16" rgb1="1 1 1" rgb2="0.3 0.3 0.3"/>
    <material name="mat_checker" texture="tex_checker"/>
    <material name="mat_gradient" texture="tex_checker"/>
    <material name="mat_noise" texture="tex_checker"/>
  </asset>
  <default><geom contype="0" conaffinity="0"/><joint damping="0.45" armature="0.003"/></default>
  <worldbody>
    <light name="key" directional="true" pos="0 0 3" dir="0 0 -1"/>
    <geom name="backdrop_wall" type="box" pos="2 0 1" size="0.02 3 2" rgba="0.8 0.8 0.8 1"/>
    <geom name="table_top" type="box" pos="0.8 0 0.1" size="0.3 0.5 0.01" rgba="0.5 0.4 0.3 1"/>
    <body name="neck" pos="0 0 0.5">
      <joint name="HeadYaw" type="hinge" axis="0 0 1" limited="true" range="-2.0857 2.0857"/>
      <inertial pos="0 0 0" mass="0.08" diaginertia="0.0001 0.0001 0.0001"/>
      <body name="head">
        <joint name="HeadPitch" type="hinge" axis="0 1 0" limited="true" range="-0.672 0.515"/>
        <inertial pos="0 0 0" mass="0.6" diaginertia="0.0026 0.0025 0.0016"/>
        <camera name="CameraTop" pos="0 0 0" xyaxes="0 -1 0 0 0 1" fovy="47.6"/>
      </body>
    </body>
    <body name="object_body" mocap="true" pos="1 0 0.5">
      <geom name="object" type="box" size="0.04 0.04 0.04" rgba="1 0 0 1"/>
    </body>
  </worldbody>
  <actuator>
    <position name="HeadYaw_pos" joint="HeadYaw" kp="12" ctrllimited="true" ctrlrange="-2.0857 2.0857"/>
    <position name="HeadPitch_pos" joint="HeadPitch" kp="12" ctrllimited="true" ctrlrange="-0.672 0.515"/>
  </actuator>
</mujoco>
)";

inline HeadWorldConfig small_config(int w = 64, int h = 64) {
  HeadWorldConfig c;
  c.mjcf_xml = kSmallMjcf;
  c.width = w;
  c.height = h;
  return c;
}

inline ObjectSpec red_box(double x, double y, double z, double half = 0.03) {
  ObjectSpec o;
  o.shape = ObjectShape::Box;
  o.half_size = {half, half, half};
  o.position = {x, y, z};
  o.rgb = {1.0, 0.0, 0.0};
  return o;
}

// The object's pixels: where the image differs from the same scene without the object.
struct Blob {
  long pixels = 0;
  double u = 0, v = 0;  // centroid, normalised
};

inline Blob object_blob(HeadWorld& w) {
  const Image with = w.render();
  ObjectSpec o = w.object();
  ObjectSpec hidden = o;
  hidden.visible = false;
  w.place_object(hidden);
  const Image without = w.render();
  w.place_object(o);
  Blob b;
  double su = 0, sv = 0;
  for (int y = 0; y < with.height; ++y)
    for (int x = 0; x < with.width; ++x) {
      const auto* p = with.pixel(x, y);
      const auto* q = without.pixel(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 30) {
        ++b.pixels;
        su += x + 0.5;
        sv += y + 0.5;
      }
    }
  if (b.pixels > 0) {
    b.u = su / b.pixels / with.width;
    b.v = sv / b.pixels / with.height;
  }
  return b;
}

inline std::uint64_t image_hash(const Image& im) { return anv1::fnv1a64(im.data.data(), im.data.size()); }

}  // namespace head_test
