#pragma once
// The services the simulated NAO serves, each added to a ServiceTable by one function, and the
// state they keep beside the backend. Service ids are those the ServiceDirectory hands out.

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "anv1/nao/camera.hpp"
#include "anv1/nao_sim/sim_backend.hpp"
#include "service_table.hpp"

namespace anv1::nao::sim {

/// Service ids of the simulated NAO (the directory's is kServiceDirectory, 1).
inline constexpr std::uint32_t kMotionServiceId = 2;
inline constexpr std::uint32_t kVideoDeviceServiceId = 3;      ///< see kMotionServiceId
inline constexpr std::uint32_t kSimulationServiceId = 4;       ///< see kMotionServiceId

/// ALMotion's state beyond the backend's yaw.
struct MotionState {
  double yaw_stiffness = 0.0;    ///< a joint without stiffness does not move
  double pitch_stiffness = 0.0;  ///< see yaw_stiffness
  double yaw_command = 0.0;      ///< the last commanded HeadYaw (getAngles without sensors), rad
  double pitch_command = 0.0;    ///< the last commanded HeadPitch (getAngles without sensors), rad
};

/// One camera subscription.
struct Subscriber {
  int camera = 0;                             ///< 0 top, 1 bottom
  Resolution resolution = Resolution::QVGA;   ///< the frames' size
  ColorSpace color_space = ColorSpace::RGB;   ///< the frames' encoding
  int fps = 5;                                ///< as asked (frames are rendered on request)
  std::uint64_t owner = 0;                    ///< the connection that subscribed (VideoState::caller)
};

/// ALVideoDevice's subscriptions.
struct VideoState {
  std::map<std::string, Subscriber> subscribers;  ///< by handle
  std::uint64_t next_handle = 0;                  ///< makes each handle unique
  int max_subscribers = 8;                        ///< subscribeCamera refuses more
  std::function<void(int)> on_count;              ///< told the count after every change; may be empty
  /// The connection whose call is being served (the server sets it before each dispatch): a
  /// subscription belongs to the connection that made it and ends with it.
  std::uint64_t caller = 0;
};

/// Ends every subscription of connection `owner` (it closed or was dropped), so that killed clients do
/// not use up max_subscribers.
void end_subscriptions_of(VideoState& state, std::uint64_t owner);

/// The ServiceDirectory (service 1) with libqi's method ids, which libqi clients expect for the
/// directory itself: service (100), services (101), machineId (108); every service is described
/// with `endpoint`, in 7 fields or, when `with_object_uid` is false, the 6 of older robots.
void add_service_directory(ServiceTable& table, std::string endpoint, bool with_object_uid);
/// ALMotion over `backend`'s HeadYaw (HeadPitch is kinematic): getAngles, setAngles, changeAngles,
/// setStiffnesses, getStiffnesses, getLimits, getBodyNames.
void add_motion(ServiceTable& table, SimBackend& backend, MotionState& state);
/// ALVideoDevice over `backend`'s camera: subscribeCamera, getImageRemote, unsubscribe,
/// getSubscribers.
void add_video_device(ServiceTable& table, SimBackend& backend, VideoState& state);
/// ANV1Simulation (anv1/nao/simulation_service.hpp): resetScene, groundTruth, objectAzimuth and
/// setObjectAzimuth over `backend`;
/// a reset also resets ALMotion's command to the backend's yaw.
void add_simulation(ServiceTable& table, SimBackend& backend, MotionState& motion);

}  // namespace anv1::nao::sim
