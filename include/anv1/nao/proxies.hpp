#pragma once
/// \file Proxies for the two NAOqi modules the experiment needs: ALMotion (the head joint) and
/// ALVideoDevice (the camera), on top of Session. Method ids are looked up by name at run time.

#include <cstdint>
#include <string>
#include <vector>

#include "anv1/core/image.hpp"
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

/// NAOqi camera resolutions.
enum class Resolution : int { QQQQVGA = 8, QQQVGA = 7, QQVGA = 0, QVGA = 1, VGA = 2 };
/// NAOqi colour spaces this client converts.
enum class ColorSpace : int { Y = 0, YUV422 = 9, RGB = 11, BGR = 13 };
/// Width and height of a resolution; throws std::invalid_argument for unknown codes.
std::pair<int, int> resolution_size(int resolution);

/// What subscribeCamera asks for. Validated by VideoDevice::subscribe_camera.
struct CameraSettings {
  std::string name = "anv1";  ///< subscriber name (the robot appends a suffix), non-empty
  int camera = 0;             ///< 0 top, 1 bottom
  int resolution = 1;         ///< 8, 7, 0, 1 or 2 (40x30 .. 640x480); default 320x240
  int color_space = 11;       ///< 0 (Y), 9 (YUV422), 11 (RGB) or 13 (BGR)
  int fps = 5;                ///< 1 .. 30
  /// Throws std::invalid_argument naming the field and the allowed values.
  void validate() const;
};

/// Converts an ALImage value (getImageRemote's array) into an RGB Image: RGB is copied, BGR
/// swapped, YUV422 (YUYV) and Y (grey) converted. Throws ProtocolError on a malformed array.
Image image_from_alimage(const Value& alimage);
/// Packs an RGB image into a colour space's bytes (the simulated NAO's camera); returns the
/// layer count through `layers`.
std::string pack_image(const Image& rgb, int color_space, int& layers);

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
