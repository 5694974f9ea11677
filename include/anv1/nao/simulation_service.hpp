#pragma once
/// \file The scene service `anv1 nao sim` offers beside ALMotion and ALVideoDevice, and that a real
/// robot lacks (docs/naoqi_protocol.md, "ANV1Simulation"). The contract between NaoHead, which uses
/// it when present, and the simulator, which serves it: names and the ground truth's array.

#include "anv1/core/head_robot.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// The service's name.
inline constexpr const char* kSimulationService = "ANV1Simulation";
/// resetScene(side s: "left" | "center" | "right", seed L) -> v: head and object to an experiment's start.
inline constexpr const char* kResetSceneMethod = "resetScene";
/// groundTruth() -> m: where the object really is, as ground_truth_value.
inline constexpr const char* kGroundTruthMethod = "groundTruth";
/// objectAzimuth() -> d: the object's azimuth about the head's yaw axis, rad, positive left.
inline constexpr const char* kObjectAzimuthMethod = "objectAzimuth";
/// setObjectAzimuth(azimuth d) -> v: moves the object on its arc about the yaw axis (the tracking task).
inline constexpr const char* kSetObjectAzimuthMethod = "setObjectAzimuth";

/// groundTruth's answer: [cell i, u d, v d, bearing d], each inside a dynamic.
Value ground_truth_value(const GroundTruth& truth);
/// Reads groundTruth's answer (numbers of any width); ProtocolError unless it has exactly 4 fields
/// and a cell id in 0..kNumCells-1.
GroundTruth ground_truth_from_value(const Value& v);

}  // namespace anv1::nao
