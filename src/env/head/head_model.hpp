#pragma once
// Private to src/env/head: HeadModel::Impl, the binding of the library to a loaded MJCF scene. It
// holds the compiled mjModel and the ids of the elements the world drives (joints, actuators), looks
// through (camera), restyles (object, table, backdrop, textures) and tests against (table, backdrop).

#include <mujoco/mujoco.h>

#include <array>
#include <vector>

#include "anv1/env/head_world.hpp"

namespace anv1 {

struct HeadModel::Impl {
  mjModel* m = nullptr;
  int yaw_joint = -1, pitch_joint = -1;
  int yaw_qpos = -1, pitch_qpos = -1, yaw_dof = -1, pitch_dof = -1;
  int yaw_act = -1, pitch_act = -1;
  int camera = -1;
  int object_geom = -1, object_mocap = -1, object_body = -1;
  int table_geom = -1;
  int key_light = -1;  ///< the light SceneLook restyles; the MJCF's other lights keep their own look
  std::vector<int> backdrop_geoms;
  /// Material per ObjectTexture; -1 for None.
  std::array<int, kNumObjectTextures> texture_material{-1, -1, -1, -1};
  int floor_geom = -1;  ///< "floor", optional: restyled only by looks with a floor texture
  /// Material "room_<name>" per SurfaceTexture (optional in the MJCF; -1 when absent, and for None).
  std::array<int, kNumSurfaceTextures> room_material{};
  /// Material photo_backdrop, photo_table, photo_floor, photo_object (optional; -1 when absent), in
  /// the order of kPhotoSlotNames, each with a kPhotoTextureSide-square 2-D texture.
  std::array<int, 4> photo_material{-1, -1, -1, -1};
  static constexpr std::array<const char*, 4> kPhotoSlotNames{"photo_backdrop", "photo_table", "photo_floor",
                                                               "photo_object"};

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (m) mj_deleteModel(m);
  }
};

}  // namespace anv1
