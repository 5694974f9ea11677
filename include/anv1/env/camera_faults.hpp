#pragma once
/// \file What a real camera (a NAO's included) does to the picture: white-balance casts, exposure
/// errors, gamma, motion blur, sensor noise and JPEG artefacts. Applied by the dataset to textured
/// scenes after rendering; a pure function of the image and the settings (noise_seed included).

#include <array>
#include <cstdint>

#include "anv1/core/image.hpp"

namespace anv1 {

/// The longest motion blur, pixels: past it the line kernel smears a cell's object over its neighbour.
constexpr int kMaxBlurLength = 31;

/// One image's camera faults. The defaults change nothing.
struct CameraFaults {
  /// Per-channel (R, G, B) gain of a wrong white balance, each in [0.5, 1.5].
  std::array<double, 3> white_balance{1.0, 1.0, 1.0};
  double exposure = 1.0;     ///< overall gain: < 1 under-, > 1 over-exposed (clipping), [0.2, 4]
  double gamma = 1.0;        ///< out = in^(1/gamma) on [0,1]: > 1 brightens mid-tones, [0.4, 2.5]
  int blur_length = 0;       ///< motion blur: pixels of a line kernel (0 or 1 = none), [0, kMaxBlurLength]
  double blur_angle = 0.0;   ///< direction of the motion, rad (0 = horizontal), finite
  double noise_sigma = 0.0;  ///< Gaussian sensor noise, standard deviation in 8-bit levels, [0, 64]
  std::uint64_t noise_seed = 0;  ///< fixes the noise
  int jpeg_quality = 0;      ///< 0 = no JPEG round trip, else the encoder's quality, [1, 100]

  /// Throws ConfigError ("CameraFaults.<field> must be <requirement>, got <value>") for the first
  /// field outside its range.
  void validate() const;
};

/// Applies `f` to `img` (1 or 3 channels; validated, std::invalid_argument otherwise) in a camera's
/// order: exposure and white balance (linear gains, clipped), gamma, motion blur, sensor noise, JPEG
/// encode + decode.
void apply_camera_faults(const CameraFaults& f, Image& img);

}  // namespace anv1
