#pragma once
// A pixel-only model of the baseline's game loop (Batchu 2017 on FlapPyBird 2014), written from its
// rules without Box2D, for one bird: the Box2D world must reproduce it frame by frame.
#include <algorithm>
#include <cstdint>
#include <deque>
#include <unordered_set>
#include <vector>

#include "anv1/env/flappy_game.hpp"

namespace anv1::test {

struct ReferenceBird {
  explicit ReferenceBird(const FlappyConfig& c, std::vector<int> gap_sequence)
      : cfg(c), gaps(std::move(gap_sequence)), y(c.bird_start_y), vel(c.bird_start_velocity) {
    add(c.first_pipe_x);
    add(c.second_pipe_x);
  }
  struct Pipe {
    double x;
    double gap;
  };
  void add(double x) { pipes.push_back({x, static_cast<double>(gaps.at(next_gap++))}); }

  static bool overlap(double ax0, double ax1, double ay0, double ay1, double bx0, double bx1, double by0, double by1) {
    // pygame Rect.clip: a positive-area intersection, touching edges do not count.
    return ax0 < bx1 && bx0 < ax1 && ay0 < by1 && by0 < ay1;
  }

  // One frame of the baseline's main loop. Returns false once dead.
  bool frame(bool flap) {
    if (!alive) return false;
    if (y < 0) {  // top of the screen, checked before the frame's credit
      alive = false;
      death = FlappyDeath::Ceiling;
      return false;
    }
    ++frames;
    bool flapped = false;
    if (flap) {
      vel = cfg.flap_velocity;
      flapped = true;
    }
    const double bx0 = cfg.bird_x, bx1 = cfg.bird_x + cfg.bird_width, by0 = y, by1 = y + cfg.bird_height;
    if (y + cfg.bird_height >= static_cast<double>(cfg.ground_y) - cfg.ground_margin) {
      alive = false;
      death = FlappyDeath::Ground;
      return false;
    }
    for (const Pipe& p : pipes) {
      if (overlap(bx0, bx1, by0, by1, p.x, p.x + cfg.pipe_width, p.gap - cfg.pipe_length, p.gap) ||
          overlap(bx0, bx1, by0, by1, p.x, p.x + cfg.pipe_width, p.gap + cfg.pipe_gap,
                  p.gap + cfg.pipe_gap + cfg.pipe_length)) {
        alive = false;
        death = FlappyDeath::Pipe;
        return false;
      }
    }
    for (const Pipe& p : pipes) {
      const double right = p.x + cfg.pipe_width;
      if (right <= cfg.bird_x && cfg.bird_x < right + cfg.scroll_speed) ++pipes_passed;
    }
    if (vel < cfg.max_fall_velocity && !flapped) vel += cfg.gravity;
    y += std::min(vel, static_cast<double>(cfg.ground_y) - y - cfg.bird_height);
    for (Pipe& p : pipes) p.x -= cfg.scroll_speed;
    if (0 < pipes.front().x && pipes.front().x < cfg.spawn_trigger_x) add(cfg.spawn_x);
    if (pipes.front().x < -cfg.pipe_width) pipes.pop_front();
    return true;
  }

  FlappyConfig cfg;
  std::vector<int> gaps;
  std::size_t next_gap = 0;
  std::deque<Pipe> pipes;
  double y, vel;
  bool alive = true;
  FlappyDeath death = FlappyDeath::None;
  int frames = 0;
  int pipes_passed = 0;
};

// A hand-written controller on the baseline's observation: flap when the bird's bottom comes within
// ~10 px of the gap's bottom edge.
inline bool hand_controller(const float* obs, const FlappyConfig& c) {
  const float y = (obs[0] + 0.5f) * c.obs_height_scale;
  const float gap_centre = (obs[2] + 0.5f) * c.obs_height_scale;
  return y + c.bird_height > gap_centre + 0.5f * c.pipe_gap - 10.0f;
}

// A hand-written planner that sees the game as a person does (the pipes on screen, not just the next
// one): it flaps only when not flapping now leaves no way to survive the next `horizon` frames, found
// by a depth-first search over flap / no flap on the pixel rules (memoised on frame, y, velocity).
class PlanningController {
 public:
  explicit PlanningController(const FlappyConfig& c, int horizon = 40) : cfg_(c), horizon_(horizon) {}

  bool flap(const FlappyGame& g, int bird) {
    pipes_ = g.pipes();
    dead_.clear();
    const FlappyBird& b = g.bird(bird);
    double y, v;
    next(b.y, b.velocity, false, y, v);
    return !safe(1, y, v);
  }

 private:
  void next(double y, double v, bool flap, double& y2, double& v2) const {
    v2 = flap ? cfg_.flap_velocity : (v < cfg_.max_fall_velocity ? v + cfg_.gravity : v);
    y2 = y + std::min(v2, static_cast<double>(cfg_.ground_y) - y - cfg_.bird_height);
  }
  bool crashes(int t, double y) const {
    if (y < 0 || y + cfg_.bird_height >= static_cast<double>(cfg_.ground_y) - cfg_.ground_margin) return true;
    for (const FlappyPipe& p : pipes_) {
      const double x = p.x - static_cast<double>(cfg_.scroll_speed) * t;
      const bool in_x = cfg_.bird_x < x + cfg_.pipe_width && x < cfg_.bird_x + cfg_.bird_width;
      if (in_x && (y < p.gap_top || y + cfg_.bird_height > p.gap_top + cfg_.pipe_gap)) return true;
    }
    return false;
  }
  bool safe(int t, double y, double v) {
    if (crashes(t, y)) return false;
    if (t >= horizon_) return true;
    const std::uint64_t key = (static_cast<std::uint64_t>(t) << 40) ^ (static_cast<std::uint64_t>(y * 64 + 1e6) << 8) ^
                              static_cast<std::uint64_t>(v + 100);
    if (dead_.count(key)) return false;
    for (bool f : {false, true}) {
      double y2, v2;
      next(y, v, f, y2, v2);
      if (safe(t + 1, y2, v2)) return true;
    }
    dead_.insert(key);
    return false;
  }
  FlappyConfig cfg_;
  int horizon_;
  std::vector<FlappyPipe> pipes_;
  std::unordered_set<std::uint64_t> dead_;
};

}  // namespace anv1::test
