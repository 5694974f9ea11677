#pragma once
// Private to src/env/head: the object's placement in the simulated scene: its pose written to the
// mocap body, and the two checks that a placement is physical and seen (overlap with the table,
// walls and floor; the line of sight from the camera).

#include <mujoco/mujoco.h>

#include <array>

#include "anv1/env/head_scene.hpp"
#include "head_model.hpp"

namespace anv1::head_detail {

/// Moves the model's object (a mocap body) to o's position and yaw; kinematics must follow.
void write_object_pose(const HeadModel::Impl& model, mjData* d, const ObjectSpec& o);

/// True when o's bounding box overlaps a backdrop geom, the table (as a solid block from the floor
/// to its top) or the floor. Needs d's kinematics.
bool object_collides(const HeadModel::Impl& model, const mjData* d, const ObjectSpec& o);

/// True when the segment from `camera` to o's centre meets a scene geom (groups 0-2, the object's
/// own body excluded) first. Needs d's kinematics.
bool object_occluded(const HeadModel::Impl& model, const mjData* d, const std::array<double, 3>& camera,
                     const ObjectSpec& o);

}  // namespace anv1::head_detail
