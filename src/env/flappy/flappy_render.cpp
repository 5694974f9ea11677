// OpenCV drawing of Flappy Bird games; OpenCV types stay in this file.
#include "anv1/env/flappy_render.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "anv1/imageio.hpp"

namespace anv1 {

namespace {
// Colours are drawn in RGB order directly (the Mat holds RGB, not OpenCV's usual BGR).
const cv::Scalar kSky(112, 197, 206), kPipe(84, 168, 44), kPipeEdge(40, 90, 20), kGround(222, 216, 149),
    kGrass(94, 178, 48), kBird(248, 200, 40), kLead(230, 60, 40), kInk(30, 30, 30), kWhite(255, 255, 255);

cv::Point pt(float x, float y, int s) {
  return {static_cast<int>(std::lround(x * s)), static_cast<int>(std::lround(y * s))};
}
}  // namespace

Image render_flappy(const FlappyGame& game, const FlappyOverlay& overlay, int scale) {
  if (scale < 1 || scale > 8) throw std::invalid_argument("render_flappy: scale must be in 1..8, got " + std::to_string(scale));
  const FlappyConfig& c = game.config();
  const int w = static_cast<int>(std::lround(c.screen_width)) * scale;
  const int h = static_cast<int>(std::lround(c.screen_height)) * scale;
  Image img(w, h, 3);
  cv::Mat m(h, w, CV_8UC3, img.data.data());
  m.setTo(kSky);
  for (const FlappyPipe& p : game.pipes()) {
    cv::Rect upper(pt(p.x, p.gap_top - c.pipe_length, scale), pt(p.x + c.pipe_width, p.gap_top, scale));
    cv::Rect lower(pt(p.x, p.gap_top + c.pipe_gap, scale), pt(p.x + c.pipe_width, p.gap_top + c.pipe_gap + c.pipe_length, scale));
    for (const cv::Rect& r : {upper, lower}) {
      cv::rectangle(m, r, kPipe, cv::FILLED);
      cv::rectangle(m, r, kPipeEdge, scale);
    }
  }
  cv::rectangle(m, cv::Rect(pt(0, c.ground_y, scale), pt(c.screen_width, c.screen_height, scale)), kGround, cv::FILLED);
  cv::rectangle(m, cv::Rect(pt(0, c.ground_y, scale), pt(c.screen_width, c.ground_y + 6, scale)), kGrass, cv::FILLED);
  // Later birds first, so that bird 0 (e.g. the champion) is drawn on top.
  for (int i = game.num_birds() - 1; i >= 0; --i) {
    const FlappyBird& b = game.bird(i);
    if (!b.alive) continue;
    cv::Point centre = pt(c.bird_x + c.bird_width / 2, b.y + c.bird_height / 2, scale);
    cv::Size axes(static_cast<int>(c.bird_width * scale / 2), static_cast<int>(c.bird_height * scale / 2));
    cv::ellipse(m, centre, axes, 0, 0, 360, i == 0 ? kLead : kBird, cv::FILLED, cv::LINE_AA);
    cv::ellipse(m, centre, axes, 0, 0, 360, kInk, scale, cv::LINE_AA);
    cv::circle(m, pt(c.bird_x + c.bird_width * 0.72f, b.y + c.bird_height * 0.32f, scale), 2 * scale, kInk, cv::FILLED);
  }
  const double fs = 0.5 * scale;
  auto text = [&](const std::string& s, cv::Point at, double size, int thick) {
    cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, size, kInk, thick + 2 * scale, cv::LINE_AA);
    cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, size, kWhite, thick, cv::LINE_AA);
  };
  const std::string score = std::to_string(game.score());
  int base = 0;
  cv::Size ts = cv::getTextSize(score, cv::FONT_HERSHEY_SIMPLEX, 1.6 * scale, 3 * scale, &base);
  text(score, cv::Point((w - ts.width) / 2, static_cast<int>(0.1 * h) + ts.height), 1.6 * scale, 3 * scale);
  std::string status = "frame " + std::to_string(game.frame()) + "  alive " + std::to_string(game.alive()) + "/" +
                       std::to_string(game.num_birds());
  if (overlay.generation >= 0) status = "gen " + std::to_string(overlay.generation) + "  " + status;
  text(status, cv::Point(6 * scale, h - 40 * scale), fs, scale);
  if (!overlay.label.empty()) text(overlay.label, cv::Point(6 * scale, h - 16 * scale), fs, scale);
  return img;
}

struct FlappyRecorder::Impl {
  std::filesystem::path path;
  Kind kind;
  double fps;
  cv::VideoWriter video;
  int frames = 0;
  int width = 0, height = 0;
  cv::Mat bgr;  // a video frame in OpenCV's channel order, reused from frame to frame
};

FlappyRecorder::FlappyRecorder(const std::filesystem::path& path, Kind kind, double fps) : impl_(std::make_unique<Impl>()) {
  if (!(fps >= 1.0 && fps <= 240.0)) throw std::invalid_argument("FlappyRecorder: fps must be in 1..240");
  impl_->path = path;
  impl_->kind = kind;
  impl_->fps = fps;
  if (kind == Kind::Frames) {
    std::error_code ec;
    std::filesystem::create_directories(path, ec);
    if (ec || !std::filesystem::is_directory(path))
      throw std::runtime_error("cannot create frames folder '" + path.string() + "'");
  } else {
    // OpenCV picks a backend by the name's extension (GStreamer, FFmpeg), which print their own text and
    // may write another codec than asked; the recorder writes MJPG in .avi with OpenCV's own writer only.
    if (path.extension() != ".avi")
      throw std::invalid_argument("FlappyRecorder: video '" + path.string() + "' must be a .avi file (MJPG)");
    const auto dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
    if (!std::filesystem::is_directory(dir))
      throw std::runtime_error("cannot write video '" + path.string() + "': folder '" + dir.string() + "' does not exist");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      throw std::runtime_error("cannot write video '" + path.string() + "': folder '" + dir.string() + "' is not writable");
  }
}

FlappyRecorder::~FlappyRecorder() {
  try {
    close();
  } catch (...) {
  }
}

void FlappyRecorder::write(const Image& frame) {
  frame.validate("FlappyRecorder: frame");  // its buffer is wrapped in a cv::Mat below
  if (frame.channels != 3 || frame.empty()) throw std::invalid_argument("FlappyRecorder: frames must be RGB");
  Impl& s = *impl_;
  if (s.frames == 0) {
    s.width = frame.width;
    s.height = frame.height;
    if (s.kind == Kind::Video) {
      s.video.open(s.path.string(), cv::CAP_OPENCV_MJPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), s.fps,
                   cv::Size(s.width, s.height), true);
      if (!s.video.isOpened()) throw std::runtime_error("cannot open video '" + s.path.string() + "' for writing (MJPG .avi)");
    }
  } else if (frame.width != s.width || frame.height != s.height) {
    throw std::invalid_argument("FlappyRecorder: frame size changed");
  }
  if (s.kind == Kind::Video) {
    cv::Mat rgb(frame.height, frame.width, CV_8UC3, const_cast<std::uint8_t*>(frame.data.data()));
    cv::cvtColor(rgb, s.bgr, cv::COLOR_RGB2BGR);
    s.video.write(s.bgr);
  } else {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06d.png", s.frames);
    write_png(frame, s.path / name);
  }
  ++s.frames;
}

int FlappyRecorder::frames() const { return impl_->frames; }

void FlappyRecorder::close() {
  if (impl_ && impl_->video.isOpened()) impl_->video.release();
}

}  // namespace anv1
