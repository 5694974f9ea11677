// The simulated NAO's ANV1Simulation service: the backend's scene set-up and ground truth.
#include <cmath>
#include <stdexcept>

#include "anv1/nao/simulation_service.hpp"
#include "services.hpp"

namespace anv1::nao::sim {

void add_simulation(ServiceTable& table, SimBackend& backend, MotionState& motion) {
  SimObject& sim = table.add(kSimulationService, kSimulationServiceId);
  SimBackend* b = &backend;
  MotionState* st = &motion;
  sim.add(100, kResetSceneMethod, "v", "(sL)", [b, st](const Args& a) {
    if (!b->reset_scene(parse_start_side(a[0].to_bytes()), a[1].to_uint()))
      throw std::runtime_error("ANV1Simulation.resetScene: this backend cannot reset its scene");
    st->yaw_command = b->yaw();
    st->pitch_command = b->pitch();
    return Value();
  });
  sim.add(101, kGroundTruthMethod, "m", "()", [b](const Args&) {
    auto g = b->ground_truth();
    if (!g) throw std::runtime_error("ANV1Simulation.groundTruth: this backend has no ground truth");
    return ground_truth_value(*g);
  });
  sim.add(102, kObjectAzimuthMethod, "d", "()", [b](const Args&) {
    auto az = b->object_azimuth();
    if (!az) throw std::runtime_error("ANV1Simulation.objectAzimuth: this backend has no object it can move");
    return Value(*az);
  });
  sim.add(103, kSetObjectAzimuthMethod, "v", "(d)", [b](const Args& a) {
    const double az = a[0].to_double();
    if (!std::isfinite(az)) throw std::runtime_error("ANV1Simulation.setObjectAzimuth: the azimuth must be finite");
    if (!b->set_object_azimuth(az))
      throw std::runtime_error("ANV1Simulation.setObjectAzimuth: this backend cannot move its object");
    return Value();
  });
}

}  // namespace anv1::nao::sim
