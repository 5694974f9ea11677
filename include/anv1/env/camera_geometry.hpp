#pragma once
/// \file Pinhole camera geometry as pure functions of the camera's pose and lens (no MuJoCo, no GL):
/// a world point to a normalised image position and back, and what a box's corners say about its
/// visibility. The head world's labels and its object placement (HeadWorld::reset, the dataset) all
/// go through these functions, so a label can never disagree with where a point was placed.
///
/// Conventions, MuJoCo's: the camera frame has x to the right, y up, and looks along -z; the depth of
/// a point is its distance along the optical axis (-z). A normalised image position (u, v) runs from
/// the image's left edge (u = 0) to its right edge (u = 1) and from its top (v = 0) to its bottom
/// (v = 1), as the rendered pixel (x, y) covers u in [x, x + 1) / width, v in [y, y + 1) / height.

#include <array>

#include "anv1/core/head_robot.hpp"

namespace anv1 {

/// Where a camera is and which way it looks (MuJoCo's cam_xpos and cam_xmat).
struct CameraPose {
  std::array<double, 3> position{0.0, 0.0, 0.0};  ///< optical centre, world coordinates, m
  /// Row-major 3x3 rotation whose columns are the camera's x (right), y (up) and z (backward) axes in
  /// world coordinates. The identity looks along world -z, x to the right.
  std::array<double, 9> rotation{1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
};

/// The image side of the pinhole: the tangents of half the fields of view.
struct CameraLens {
  double tan_half_fovx = 1.0;  ///< tan(horizontal field of view / 2)
  double tan_half_fovy = 1.0;  ///< tan(vertical field of view / 2)
  /// The lens of a `width` x `height` image of square pixels whose vertical field of view is
  /// `fovy_deg` degrees; the horizontal one follows from the aspect ratio.
  static CameraLens from_fovy(double fovy_deg, int width, int height);
};

/// A normalised image position; inside the image when both lie in [0, 1).
struct ImagePoint {
  double u = 0.0;  ///< 0 left edge .. 1 right edge
  double v = 0.0;  ///< 0 top edge .. 1 bottom edge
};

/// A point at this depth or less counts as behind the camera: it has no image position.
inline constexpr double kMinCameraDepth = 1e-9;

/// `world` in the camera frame (x right, y up, looking along -z).
std::array<double, 3> to_camera_frame(const CameraPose& pose, const std::array<double, 3>& world);

/// True when the camera-frame point lies in front of the camera (depth above kMinCameraDepth).
bool in_front_of_camera(const std::array<double, 3>& camera_point);

/// The image position of a camera-frame point in front of the camera (in_front_of_camera); it lies
/// outside [0, 1) when the point is beside the view.
ImagePoint image_position(const CameraLens& lens, const std::array<double, 3>& camera_point);

/// The 3x3 cell that an image position falls in; Cell::None outside the image.
Cell cell_of(const ImagePoint& p);

/// A world point's ground truth: its image position and cell, and its bearing (azimuth off the optical
/// axis, radians, positive to the camera's left). A point behind the camera has cell None, v = 0.5 and
/// u = -1 when it lies to the left of the optical axis's plane, 2 otherwise.
GroundTruth project_point(const CameraPose& pose, const CameraLens& lens, const std::array<double, 3>& world);

/// The world point at image position (u, v) and `depth` along the optical axis: for depth > 0,
/// project_point of it gives back (u, v).
std::array<double, 3> unproject_point(const CameraPose& pose, const CameraLens& lens, double u, double v,
                                      double depth);

/// How a box (its centre and its eight corners) projects into the image.
struct BoxProjection {
  GroundTruth centre;             ///< of the box's centre (cell None when it is out of view)
  double u_min = 0, u_max = 0;    ///< bounds of the projected corners in front of the camera
  double v_min = 0, v_max = 0;    ///< (the whole box's bounds when all_in_front)
  bool all_in_front = false;      ///< every corner lies in front of the camera
  /// No part of the box can be in the image: every corner behind the camera, or all in front and
  /// beyond one image edge. (A box in front of several edges at once may still be out of view: this
  /// is the sure case only.)
  bool fully_out_of_view = false;
  bool fully_in_view = false;     ///< every corner in front and inside the image
};

/// Projects a box given by its centre and its eight corners (world coordinates).
BoxProjection project_box(const CameraPose& pose, const CameraLens& lens, const std::array<double, 3>& centre,
                          const std::array<std::array<double, 3>, 8>& corners);

}  // namespace anv1
