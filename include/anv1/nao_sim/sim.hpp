#pragma once
/// \file The simulated NAO: a qi messaging server (service directory, ALMotion, ALVideoDevice)
/// over a narrow backend, so that any NAOqi client (this library, libqi, Choregraphe scripts)
/// drives a simulated head as it would a robot. `anv1 nao sim` serves the MuJoCo head world
/// through it; tests use a fake or the kinematic backend.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "anv1/core/head_robot.hpp"
#include "anv1/core/image.hpp"
#include "anv1/nao/message.hpp"

namespace anv1::nao {

/// What the simulated NAO needs of a simulated head. Called from the server's thread only.
class SimBackend {
 public:
  virtual ~SimBackend() = default;
  /// Current (sensed) HeadYaw, rad.
  virtual double yaw() = 0;
  /// Starts a move towards `target` (already clamped to yaw_limits) at `fraction_max_speed` of
  /// max_yaw_velocity(); non-blocking, as ALMotion.setAngles.
  virtual void set_yaw_target(double target, double fraction_max_speed) = 0;
  /// Advances the simulation by `seconds` (> 0).
  virtual void advance(double seconds) = 0;
  /// The camera image, RGB, `width` x `height`.
  virtual Image render(int width, int height) = 0;
  /// HeadYaw's range, rad (min, max).
  virtual std::pair<double, double> yaw_limits() = 0;
  /// HeadYaw's top speed, rad/s (NAO: 8.27).
  virtual double max_yaw_velocity() { return 8.26818; }
  /// Sets up an experiment's start (head and object), as HeadRobot::reset. Served as
  /// ANV1Simulation.resetScene; false when the backend cannot (the call then gets an Error).
  virtual bool reset_scene(StartSide, std::uint64_t) { return false; }
  /// Where the object really is; served as ANV1Simulation.groundTruth.
  virtual std::optional<GroundTruth> ground_truth() { return std::nullopt; }
};

/// Name of the extra service the simulated NAO offers beside ALMotion and ALVideoDevice:
/// resetScene(side "left"|"center"|"right", seed L) and groundTruth() -> [cell, u, v, bearing].
/// A real robot has no such service; NaoHead uses it when present.
inline constexpr const char* kSimulationService = "ANV1Simulation";

/// A backend without physics or MuJoCo: the yaw moves at constant speed towards its target and the
/// camera sees a flat scene with one red disc at a fixed bearing (pinhole, NAO's 60.9 deg field of
/// view). For tests and for serving a NAO where the MuJoCo world is not wanted.
class KinematicBackend : public SimBackend {
 public:
  /// `object_bearing`: the disc's azimuth in the world, rad (positive = robot's left).
  explicit KinematicBackend(double object_bearing = 0.3, std::pair<double, double> limits = {-2.0857, 2.0857});
  /// The yaw now, rad.
  double yaw() override { return yaw_; }
  /// Target clamped to the limits; speed = fraction x max_yaw_velocity().
  void set_yaw_target(double target, double fraction_max_speed) override;
  /// Moves the yaw towards its target at the set speed, without overshoot.
  void advance(double seconds) override;
  /// Grey background, the red disc where the pinhole camera sees it.
  Image render(int width, int height) override;
  /// The limits given to the constructor.
  std::pair<double, double> yaw_limits() override { return limits_; }
  /// Head to yaw 0; the disc to the left (+0.35 rad), centre (0) or right (-0.35 rad) of the view,
  /// moved by up to +-0.03 rad by the seed.
  bool reset_scene(StartSide side, std::uint64_t seed) override;
  /// The disc's projected centre and cell (None out of view).
  std::optional<GroundTruth> ground_truth() override;
  /// Places the head immediately (tests).
  void set_yaw(double y) { yaw_ = target_ = y; }

 private:
  double bearing_;
  std::pair<double, double> limits_;
  double yaw_ = 0.0, target_ = 0.0, speed_ = 0.0;
};

/// Settings of the simulated NAO; validated by SimServer (std::invalid_argument naming the field).
struct SimServerConfig {
  std::string listen = "tcp://127.0.0.1:9559";  ///< tcp://host:port; port 0 picks a free port
  int max_clients = 16;                          ///< concurrent connections, 1 .. 1024
  std::uint32_t max_message_bytes = 1u << 20;    ///< largest request body, 1 KiB .. 1 GiB
  std::chrono::milliseconds write_timeout{5000}; ///< a client that does not read is dropped, 1 ms .. 60 s
  bool real_time = true;          ///< advance the backend by the wall-clock time between requests
  double max_advance = 0.5;       ///< s, longest single advance (a paused server does not jump), (0, 10]
  /// Simulated seconds per wall-clock second, (0, 1000]: above 1 the head moves faster than a NAO's
  /// (experiments finish sooner; NaoHead still waits for each move to settle).
  double time_scale = 1.0;
  bool service_info_object_uid = true;  ///< false: 6-field ServiceInfo, as older NAOqi
  int max_subscribers = 8;        ///< camera subscriptions alive at once, 1 .. 64 (NAOqi refuses more)
  std::string auth_user;          ///< when set, clients must send this auth_user...
  std::string auth_token;         ///< ...and this auth_token
  /// Throws std::invalid_argument when a field is out of range.
  void validate() const;
};

/// Counters, for tests and the CLI.
struct SimServerStats {
  std::uint64_t connections = 0;  ///< accepted so far
  std::uint64_t calls = 0;        ///< Call messages answered (Reply or Error)
  std::uint64_t errors = 0;       ///< Error replies sent
  int subscribers = 0;            ///< camera subscriptions alive now
};

/// The simulated NAO server. Binds in the constructor (so the port is known at once); serves on a
/// background thread after start(), or in the caller's thread with run().
class SimServer {
 public:
  /// Binds `config.listen`; `backend` must outlive the server.
  SimServer(SimBackend& backend, SimServerConfig config = {});
  /// Stops and joins the thread, closes every socket.
  ~SimServer();
  SimServer(const SimServer&) = delete;
  SimServer& operator=(const SimServer&) = delete;
  /// The bound port (the picked one when the config said 0).
  std::uint16_t port() const;
  /// tcp://host:port actually bound.
  std::string url() const;
  /// Serves on a background thread until stop() or destruction.
  void start();
  /// Serves in this thread until `stop` becomes true (checked every 50 ms) or stop() is called.
  void run(const std::atomic<bool>& stop);
  /// Asks the loop to end; returns at once (the destructor joins).
  void stop();
  /// A snapshot of the counters.
  SimServerStats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::thread thread_;
};

}  // namespace anv1::nao
