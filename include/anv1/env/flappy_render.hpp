#pragma once
/// \file Drawing Flappy Bird games for people (OpenCV underneath): frames as anv1::Image, written to
/// an MJPG .avi video or to numbered PNG files.

#include <filesystem>
#include <memory>
#include <string>

#include "anv1/env/flappy_game.hpp"
#include "anv1/core/image.hpp"

namespace anv1 {

/// Text drawn over a frame besides the score.
struct FlappyOverlay {
  int generation = -1;  ///< shown as "gen N" when >= 0
  std::string label;    ///< free text, e.g. "anv1 seed 3"
};

/// Renders the game's current state: sky, pipes, ground, living birds (the first bird red, others
/// yellow), the score (pipes passed), generation, frame and living birds. `scale` >= 1 enlarges the
/// 288 x 512 screen. RGB, rows top-down.
Image render_flappy(const FlappyGame& game, const FlappyOverlay& overlay = {}, int scale = 1);

/// Writes frames to a video file (MJPG in .avi, 30 fps) or to PNG files frame_000000.png, ... in a folder.
class FlappyRecorder {
 public:
  enum class Kind { Video, Frames };
  /// Opens the video (a .avi name, else std::invalid_argument; written by OpenCV's own MJPG writer, so no
  /// codec library prints anything) or creates the frames folder; throws std::runtime_error naming the
  /// path when its folder is missing or not writable. `fps` in 1..240.
  FlappyRecorder(const std::filesystem::path& path, Kind kind, double fps = 30.0);
  ~FlappyRecorder();
  FlappyRecorder(const FlappyRecorder&) = delete;
  FlappyRecorder& operator=(const FlappyRecorder&) = delete;

  /// Appends one frame; every frame must have the first frame's size. Throws std::runtime_error on a
  /// failed write.
  void write(const Image& frame);
  /// Frames written so far.
  int frames() const;
  /// Finishes the file (also done by the destructor).
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace anv1
