#pragma once
/// \file Proxies for the two NAOqi modules the experiment needs: ALMotion (the head joint) and
/// ALVideoDevice (the camera), on top of Session. Method ids are looked up by name at run time; the
/// camera's codes and image array are in anv1/nao/camera.hpp.

#include <cstdint>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"
#include "anv1/nao/camera.hpp"
#include "anv1/nao/remote_object.hpp"
#include "anv1/nao/session.hpp"

namespace anv1::nao {

/// A joint's limits as ALMotion.getLimits reports them.
struct JointLimits {
  double min = 0.0;           ///< rad
  double max = 0.0;           ///< rad
  double max_velocity = 0.0;  ///< rad/s (0 when the robot does not say)
  double max_torque = 0.0;    ///< N.m (0 when the robot does not say)
};

/// ALMotion: joint angles, stiffness and limits.
class Motion {
 public:
  /// Resolves "ALMotion" on `session`.
  explicit Motion(Session& session);
  /// Wraps an already resolved object.
  explicit Motion(RemoteObject object);
  /// getAngles(names, useSensors): one angle (rad) per joint; `use_sensors` reads the encoders
  /// instead of the last command.
  std::vector<double> get_angles(const std::vector<std::string>& names, bool use_sensors);
  /// One joint's angle.
  double get_angle(const std::string& name, bool use_sensors);
  /// setAngles(names, angles, fractionMaxSpeed): non-blocking; fraction in (0, 1].
  void set_angles(const std::vector<std::string>& names, const std::vector<double>& angles, double fraction_max_speed);
  /// changeAngles(names, changes, fractionMaxSpeed): non-blocking, relative.
  void change_angles(const std::vector<std::string>& names, const std::vector<double>& changes,
                     double fraction_max_speed);
  /// setStiffnesses(names, stiffnesses), each in [0, 1].
  void set_stiffnesses(const std::vector<std::string>& names, const std::vector<double>& stiffnesses);
  /// getLimits(name): the limits of a joint, or of each joint of a chain.
  std::vector<JointLimits> get_limits(const std::string& name);
  /// The underlying object (for other methods).
  RemoteObject& object() { return object_; }

 private:
  RemoteObject object_;
};

/// ALVideoDevice: camera subscriptions and frames.
class VideoDevice {
 public:
  /// Resolves "ALVideoDevice" on `session`.
  explicit VideoDevice(Session& session);
  /// Wraps an already resolved object.
  explicit VideoDevice(RemoteObject object);
  /// subscribeCamera: returns the handle. Prefer CameraSubscription, which always releases it.
  std::string subscribe_camera(const CameraSettings& settings);
  /// getImageRemote(handle) converted to RGB.
  Image get_image_remote(const std::string& handle);
  /// unsubscribe(handle). `cancellable` = false still runs while a Ctrl-C unwinds.
  void unsubscribe(const std::string& handle, bool cancellable = true);
  /// The underlying object.
  RemoteObject& object() { return object_; }

 private:
  RemoteObject object_;
};

/// A camera subscription released on destruction, also while an exception (or a Ctrl-C, through
/// the cancel flag) unwinds: subscriptions that are never released pile up on the robot.
class CameraSubscription {
 public:
  /// Subscribes with `settings`; `video` must outlive the subscription.
  CameraSubscription(VideoDevice& video, const CameraSettings& settings);
  /// Unsubscribes (errors are swallowed: a destructor cannot report them).
  ~CameraSubscription();
  CameraSubscription(const CameraSubscription&) = delete;
  CameraSubscription& operator=(const CameraSubscription&) = delete;
  /// One frame, RGB.
  Image frame();
  /// The robot's handle.
  const std::string& handle() const { return handle_; }
  /// Unsubscribes now, reporting errors (idempotent).
  void release();

 private:
  VideoDevice* video_;
  std::string handle_;
  bool active_ = false;
};

}  // namespace anv1::nao
