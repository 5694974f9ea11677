#pragma once
/// \file The NAO V5/V6 head and top camera as Aldebaran's hardware documentation gives them (joints and
/// video pages). The simulated worlds and the qi-protocol simulator take their defaults from here; the
/// client reads a real robot's own limits at run time (ALMotion.getLimits) and never trusts these.

namespace anv1::nao_spec {

/// HeadYaw range, radians (+-119.5 deg). Positive turns the head to the robot's left.
inline constexpr double kHeadYawMin = -2.0857;
inline constexpr double kHeadYawMax = 2.0857;
/// HeadYaw top speed, rad/s.
inline constexpr double kHeadYawMaxVelocity = 8.26818;
/// HeadPitch range at zero yaw, radians (-38.5 .. +29.5 deg; narrower at large yaw). Positive looks down.
inline constexpr double kHeadPitchMin = -0.671952;
inline constexpr double kHeadPitchMax = 0.514872;

/// Top camera field of view, degrees (horizontal x vertical, for its 4:3 images).
inline constexpr double kTopCameraHorizontalFovDeg = 60.97;
inline constexpr double kTopCameraVerticalFovDeg = 47.64;
/// Its largest image (kVGA), pixels.
inline constexpr int kTopCameraWidth = 640;
inline constexpr int kTopCameraHeight = 480;

}  // namespace anv1::nao_spec
