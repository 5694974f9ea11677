#pragma once
/// \file Flappy Bird on Box2D 2.4: the 2014 FlapPyBird game as the paper's baseline (Batchu 2017) plays
/// it, with every bird of a generation in one world.
///
/// Units. The game's rules are in pixels and frames (30 frames per second on screen). The Box2D world
/// uses metres and seconds with 32 px = 1 m and one Box2D step of 1/32 s per frame, so 1 px/frame is
/// exactly 1 m/s. Both factors are powers of two: every displacement the rules produce (whole pixels per
/// frame) and every position reached is exactly representable in float, so the Box2D state never drifts
/// from the pixel game and a seed gives bit-identical trajectories on any thread count. Box2D frame:
/// x right, y up, origin at the screen's top-left corner (x_m = x_px / 32, y_m = -y_px / 32).
///
/// Physics in Box2D. Birds are dynamic bodies with zero gravity and zero-density sensor boxes; each
/// frame the baseline's kinematics (a flap sets the vertical velocity to -9 px/frame, otherwise +1 per
/// frame while below 10) set the body's linear velocity and Box2D integrates it. Pipes are kinematic
/// bodies scrolling at -4 px/frame; ground and ceiling are static. Deaths come from Box2D contacts:
/// a step's collide phase tests the positions reached by the previous step, which is exactly the
/// baseline's order (check for a crash, then move). Birds are filtered out of each other's collisions
/// (collision categories), so they share one pipe sequence without interacting.
///
/// One frame, in the baseline's order (docs/baseline.md gives the original's rules and constants):
///   1. a bird above the top of the screen (y < 0) dies, without credit for this frame;
///   2. every living bird earns fitness_per_frame;
///   3. each living bird observes and acts (flap or not);
///   4. a bird touching the ground (bottom >= ground_y - 1) or a pipe dies (it keeps this frame's credit);
///   5. survivors earn fitness_per_pipe when a pipe's right edge passes their x (the next pipe switches);
///   6. birds move (a bird about to fall through the ground lands on it), pipes scroll, a new pipe
///      appears when the first pipe's x drops below 5 px, a pipe leaves when fully off screen.
///
/// Hitboxes are the sprites' rectangles (FlapPyBird's first, rectangle test; its per-pixel sprite masks
/// are not reproduced). Box2D polygons carry a 0.01 m skin, so the bird's shape is made `hitbox_inset`
/// px smaller than its rectangle on every side: rectangles that merely touch along a pixel edge do not
/// collide (as pygame's Rect.clip), and a 1 px overlap does, with half a pixel to spare either way.

#include <cstdint>
#include <memory>
#include <vector>

namespace anv1 {

/// Every constant of the game. Defaults: FlapPyBird 2014 as used by the baseline (pixels, frames).
struct FlappyConfig {
  // Screen and ground.
  float screen_width = 288.0f;    ///< px; for rendering
  float screen_height = 512.0f;   ///< px
  float ground_y = 404.48f;       ///< top of the ground, 0.79 * 512 px
  float ground_margin = 1.0f;     ///< a bird dies when its bottom >= ground_y - ground_margin (baseline: 1)
  bool ceiling_kills = true;      ///< a bird dies when its top is above the screen (y < 0)

  // The bird.
  float bird_x = 57.0f;               ///< px, left edge, fixed (0.2 * 288)
  float bird_width = 34.0f;           ///< px
  float bird_height = 24.0f;          ///< px
  float bird_start_y = 244.0f;        ///< px, top edge, (512 - 24) / 2
  float bird_start_velocity = -9.0f;  ///< px/frame (negative = up)
  float flap_velocity = -9.0f;        ///< px/frame, set by a flap
  float gravity = 1.0f;               ///< px/frame added each frame without a flap while below max_fall_velocity
  float max_fall_velocity = 10.0f;    ///< px/frame

  // Pipes.
  float pipe_width = 52.0f;    ///< px
  float pipe_length = 320.0f;  ///< px, each of the upper and lower pipe
  float pipe_gap = 100.0f;     ///< px between the upper pipe's bottom and the lower pipe's top
  int gap_top_min = 80;        ///< px, the gap's top is drawn uniformly from gap_top_min..gap_top_max
  int gap_top_max = 221;       ///< px, inclusive (baseline: randrange(0, 142) + 80)
  float scroll_speed = 4.0f;   ///< px/frame, pipes move left
  float first_pipe_x = 488.0f;   ///< px, left edge of the first pipe (288 + 200)
  float second_pipe_x = 632.0f;  ///< px (288 + 200 + 144)
  float spawn_x = 298.0f;        ///< px, where later pipes appear (288 + 10)
  float spawn_trigger_x = 5.0f;  ///< px, a new pipe appears when the first pipe's x first drops below this

  // Rules.
  int max_frames = 10000;          ///< frame cap: ends games that good birds would play forever
  double fitness_per_frame = 1.0;  ///< per frame alive
  double fitness_per_pipe = 25.0;  ///< per pipe passed

  // Observation scales (the baseline's): y / obs_height_scale - 0.5, x / obs_distance_scale - 0.5.
  float obs_height_scale = 512.0f;
  float obs_distance_scale = 450.0f;
  /// The baseline keeps its own copy of the next pipe's x: it starts at the first pipe's x and the
  /// scroll speed is subtracted before it is read in each frame, so until the first pipe is passed the
  /// distance input sees that pipe scroll_speed px nearer than it is (488 - 4 in frame 0); from the
  /// first pass on it re-reads the true x and both agree. true (the baseline's) reproduces this;
  /// false reads the true x throughout.
  bool first_pipe_read_early = true;

  // Box2D mapping.
  float pixels_per_meter = 32.0f;  ///< px per Box2D metre
  float time_step = 1.0f / 32.0f;  ///< Box2D seconds per frame
  float hitbox_inset = 0.5f;       ///< px the bird's Box2D shape is smaller than its sprite rectangle per side

  /// Throws std::invalid_argument naming the field and its allowed range on any inconsistent value.
  void validate() const;
};

/// How a bird died.
enum class FlappyDeath : std::uint8_t { None, Ground, Pipe, Ceiling };

/// "none", "ground", "pipe", "ceiling".
const char* flappy_death_name(FlappyDeath d);

/// One bird's state, in pixels and frames.
struct FlappyBird {
  float y = 0.0f;         ///< top edge, px (screen coordinates, down is positive)
  float velocity = 0.0f;  ///< px/frame
  bool alive = true;
  FlappyDeath death = FlappyDeath::None;
  int death_frame = -1;   ///< frame in which it died, -1 while alive
  int frames = 0;         ///< frames credited
  int pipes = 0;          ///< pipes passed
  double fitness = 0.0;   ///< frames * fitness_per_frame + pipes * fitness_per_pipe
};

/// One pipe pair on screen.
struct FlappyPipe {
  float x = 0.0f;        ///< left edge, px
  float gap_top = 0.0f;  ///< bottom of the upper pipe, px; the lower pipe starts at gap_top + pipe_gap
  bool passed = false;   ///< its right edge has passed the birds' x
};

/// The first `n` gap tops (px) of the pipe sequence that `seed` gives: what every bird of a game with
/// that seed meets, in order.
std::vector<int> flappy_pipe_gaps(const FlappyConfig& cfg, std::uint64_t seed, int n);

/// One game: `num_birds` birds, one pipe sequence from `pipe_seed`. The birds live in Box2D worlds of at
/// most birds_per_world() birds, each world with its own ground, ceiling and copy of the pipes, so the
/// cost per bird-frame does not grow with the population (in one world, Box2D's broad phase would pair
/// every two overlapping birds before the collision filter drops the pair). Birds never interact, so
/// the split changes no number.
/// Not copyable; one per thread (several games with the same seed on several threads are equivalent
/// to one game with all their birds, since birds never interact).
class FlappyGame {
 public:
  /// Validates `cfg`; num_birds in 1..1000000.
  FlappyGame(const FlappyConfig& cfg, int num_birds, std::uint64_t pipe_seed);
  ~FlappyGame();
  FlappyGame(const FlappyGame&) = delete;
  FlappyGame& operator=(const FlappyGame&) = delete;

  const FlappyConfig& config() const;
  int num_birds() const;
  /// Frames played so far.
  int frame() const;
  /// Birds still alive.
  int alive() const;
  /// True once every bird is dead or max_frames frames have been played.
  bool done() const;
  /// Pipes passed by the birds (the on-screen score).
  int score() const;

  /// The baseline's 3 inputs for bird i: {y / 512 - 0.5, next pipe's left x / 450 - 0.5,
  /// gap centre y / 512 - 0.5}, heights capped at obs_height_scale first. Written to out[0..2].
  /// The next pipe is the first one whose right edge has not yet passed the birds' x. Until the first
  /// pipe is passed its x reads scroll_speed px early when first_pipe_read_early (the baseline's).
  void observe(int bird, float* out) const;
  /// Advances one frame. flap[i] != 0: bird i flaps (ignored for dead birds). flap.size() must be
  /// num_birds(); throws std::logic_error once done().
  void step(const std::vector<std::uint8_t>& flap);

  /// State of bird i (0 <= i < num_birds(), checked).
  const FlappyBird& bird(int i) const;
  /// Pipes in order, nearest first.
  std::vector<FlappyPipe> pipes() const;
  /// Gap tops of every pipe created so far (a prefix of flappy_pipe_gaps for this seed).
  const std::vector<int>& gap_history() const;
  /// Fixture pairs Box2D's broad phase has proposed to the collision filter since the game began, over
  /// all worlds: the work that would grow as N^2 if all birds shared one world.
  long long candidate_pairs() const;
  /// The most birds one Box2D world holds.
  static int birds_per_world();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace anv1
