// The Flappy Bird world on Box2D 2.4. See include/anv1/env/flappy_game.hpp for the units and the frame order.
#include "anv1/env/flappy_game.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

#include "anv1/core/rng.hpp"
#include "anv1/core/validate.hpp"

namespace anv1 {

namespace {

// Collision categories: birds meet the world, never each other.
constexpr std::uint16_t kBirdCategory = 0x0001;
constexpr std::uint16_t kGroundCategory = 0x0002;
constexpr std::uint16_t kPipeCategory = 0x0004;
constexpr std::uint16_t kCeilingCategory = 0x0008;

// Fixture user data: what killing fixture this is.
constexpr std::uintptr_t kTagGround = 1, kTagPipe = 2, kTagCeiling = 3;

// Which cause a bird touching several things at once is reported with (the baseline's test order).
int death_rank(FlappyDeath d) {
  switch (d) {
    case FlappyDeath::Ceiling: return 3;
    case FlappyDeath::Ground: return 2;
    case FlappyDeath::Pipe: return 1;
    case FlappyDeath::None: return 0;
  }
  return 0;
}

std::string num(double v) { return format_number(v); }

// ConfigError("FlappyConfig.<field> must be <range>, got <value>") unless ok.
void require_field(bool ok, const char* field, const std::string& range, double got) {
  require(ok, std::string("FlappyConfig.") + field, range, num(got));
}

void require_positive(float v, const char* field, float max = 1e6f) {
  require_field(std::isfinite(v) && v > 0.0f && v <= max, field, "in (0, " + num(max) + "]", v);
}

}  // namespace

void FlappyConfig::validate() const {
  require_positive(screen_width, "screen_width", 10000.0f);
  require_positive(screen_height, "screen_height", 10000.0f);
  require_field(std::isfinite(ground_y) && ground_y > 0.0f && ground_y <= screen_height, "ground_y",
          "in (0, screen_height = " + num(screen_height) + "]", ground_y);
  require_field(std::isfinite(ground_margin) && ground_margin >= 0.0f && ground_margin < ground_y, "ground_margin",
          "in [0, ground_y)", ground_margin);
  require_positive(bird_width, "bird_width", 1000.0f);
  require_positive(bird_height, "bird_height", 1000.0f);
  require_field(std::isfinite(bird_x) && bird_x >= 0.0f && bird_x + bird_width <= screen_width, "bird_x",
          "in [0, screen_width - bird_width = " + num(screen_width - bird_width) + "]", bird_x);
  const float lowest_start = ground_y - ground_margin - bird_height;
  require_field(std::isfinite(bird_start_y) && bird_start_y >= 0.0f && bird_start_y < lowest_start, "bird_start_y",
          "in [0, ground_y - ground_margin - bird_height = " + num(lowest_start) + ") so the bird starts alive",
          bird_start_y);
  require_field(std::isfinite(pixels_per_meter) && pixels_per_meter >= 1.0f && pixels_per_meter <= 1000.0f,
          "pixels_per_meter", "in [1, 1000]", pixels_per_meter);
  require_field(std::isfinite(time_step) && time_step > 0.0f && time_step <= 1.0f, "time_step", "in (0, 1] s", time_step);
  // Box2D clamps a body's translation to b2_maxTranslation (2 m) per step; keep every speed below it.
  const float max_speed = 2.0f * pixels_per_meter * 0.99f;
  auto speed = [&](float v, const char* field) {
    require_field(std::isfinite(v) && std::abs(v) <= max_speed, field,
            "finite with |value| <= " + num(max_speed) + " px/frame (Box2D's 2 m per step)", v);
  };
  speed(bird_start_velocity, "bird_start_velocity");
  speed(flap_velocity, "flap_velocity");
  speed(max_fall_velocity, "max_fall_velocity");
  require_field(max_fall_velocity > 0.0f, "max_fall_velocity", "> 0", max_fall_velocity);
  require_field(std::isfinite(gravity) && gravity >= 0.0f && gravity <= max_fall_velocity, "gravity",
          "in [0, max_fall_velocity]", gravity);
  speed(scroll_speed, "scroll_speed");
  require_field(scroll_speed > 0.0f, "scroll_speed", "> 0", scroll_speed);
  require_positive(pipe_width, "pipe_width", 10000.0f);
  require_positive(pipe_length, "pipe_length", 100000.0f);
  require_field(std::isfinite(pipe_gap) && pipe_gap > bird_height, "pipe_gap",
          "> bird_height (" + num(bird_height) + ") so the game is playable", pipe_gap);
  require_field(gap_top_min >= 0, "gap_top_min", ">= 0", gap_top_min);
  require_field(gap_top_max >= gap_top_min && gap_top_max + pipe_gap <= ground_y, "gap_top_max",
          "in [gap_top_min, ground_y - pipe_gap = " + num(ground_y - pipe_gap) + "]", gap_top_max);
  require_field(std::isfinite(first_pipe_x) && first_pipe_x > bird_x + bird_width, "first_pipe_x",
          "> bird_x + bird_width (" + num(bird_x + bird_width) + ")", first_pipe_x);
  require_field(std::isfinite(second_pipe_x) && second_pipe_x > first_pipe_x, "second_pipe_x", "> first_pipe_x",
          second_pipe_x);
  require_field(std::isfinite(spawn_trigger_x) && spawn_trigger_x > -pipe_width && spawn_trigger_x < first_pipe_x,
          "spawn_trigger_x", "in (-pipe_width, first_pipe_x)", spawn_trigger_x);
  require_field(std::isfinite(spawn_x) && spawn_x > spawn_trigger_x && spawn_x <= 100000.0f, "spawn_x",
          "in (spawn_trigger_x, 100000]", spawn_x);
  require_field(max_frames >= 1 && max_frames <= 100000000, "max_frames", "in 1..100000000", max_frames);
  require_field(std::isfinite(fitness_per_frame) && std::abs(fitness_per_frame) <= 1e6, "fitness_per_frame",
          "finite, |value| <= 1e6", fitness_per_frame);
  require_field(std::isfinite(fitness_per_pipe) && std::abs(fitness_per_pipe) <= 1e6, "fitness_per_pipe",
          "finite, |value| <= 1e6", fitness_per_pipe);
  require_positive(obs_height_scale, "obs_height_scale");
  require_positive(obs_distance_scale, "obs_distance_scale");
  require_field(std::isfinite(hitbox_inset) && hitbox_inset >= 0.0f && hitbox_inset < std::min(bird_width, bird_height) / 4,
          "hitbox_inset", "in [0, min(bird_width, bird_height) / 4)", hitbox_inset);
}

const char* flappy_death_name(FlappyDeath d) {
  switch (d) {
    case FlappyDeath::None: return "none";
    case FlappyDeath::Ground: return "ground";
    case FlappyDeath::Pipe: return "pipe";
    case FlappyDeath::Ceiling: return "ceiling";
  }
  return "?";
}

namespace {
// One pipe sequence per seed: the n-th gap is the n-th draw, whichever birds fly.
struct PipeDraw {
  explicit PipeDraw(const FlappyConfig& c, std::uint64_t seed)
      : rng(derive_seed(seed, {0x9199e})), lo(c.gap_top_min), span(static_cast<std::uint64_t>(c.gap_top_max - c.gap_top_min + 1)) {}
  int next() { return lo + static_cast<int>(rng.below(span)); }
  Rng rng;
  int lo;
  std::uint64_t span;
};
}  // namespace

std::vector<int> flappy_pipe_gaps(const FlappyConfig& cfg, std::uint64_t seed, int n) {
  cfg.validate();
  require_at_least("flappy_pipe_gaps.n", n, 0);
  PipeDraw d(cfg, seed);
  std::vector<int> out(static_cast<std::size_t>(n));
  for (int& g : out) g = d.next();
  return out;
}

// Counts the fixture pairs the broad phase proposes (they all reach the filter: no two fixtures of one
// body, no pair twice), then applies Box2D's own category/mask rule.
class PairCounter : public b2ContactFilter {
 public:
  bool ShouldCollide(b2Fixture* a, b2Fixture* b) override {
    ++pairs;
    return b2ContactFilter::ShouldCollide(a, b);
  }
  long long pairs = 0;
};

struct FlappyGame::Impl {
  // Birds never meet, but Box2D's broad phase proposes every two overlapping fixtures before the
  // collision filter drops the pair, and all birds start on one spot: one world of N birds stores
  // ~N^2/2 pairs per step (quadratic time, and a crash near N = 100000). So birds live in worlds of at
  // most kBirdsPerWorld, each with its own ground, ceiling and copy of the pipe sequence. A bird's
  // contacts, and so its game, depend only on its own body and the world's fixed bodies: every number
  // is the same as in one world.
  static constexpr int kBirdsPerWorld = 64;

  // One Box2D world: its share of the birds and one body per pipe of the game, in the game's order.
  struct World {
    World() : world(b2Vec2(0.0f, 0.0f)) {
      world.SetAllowSleeping(false);      // a bird at the top of its arc has velocity 0 for a frame
      world.SetContinuousPhysics(false);  // sensors only: no time of impact needed
      world.SetContactFilter(&counter);
    }
    b2World world;
    PairCounter counter;
    std::deque<b2Body*> pipes;
    std::vector<b2Body*> parked;
  };

  struct Pipe {
    FlappyPipe state;
    bool spawned_next = false;  // this pipe already triggered its successor
  };

  Impl(const FlappyConfig& c, int n, std::uint64_t seed)
      : cfg(c), draw(c, seed), birds(static_cast<std::size_t>(n)), bodies(static_cast<std::size_t>(n)),
        m_per_px(1.0f / c.pixels_per_meter), v_per_px_frame(1.0f / (c.pixels_per_meter * c.time_step)) {
    const int nworlds = (n + kBirdsPerWorld - 1) / kBirdsPerWorld;
    for (int w = 0; w < nworlds; ++w) {
      worlds.push_back(std::make_unique<World>());
      add_fixed_bodies(worlds.back()->world);
    }
    // Birds: dynamic, gravity off, one zero-density sensor box each (density 0 keeps the centre of
    // mass at the body origin, so positions stay exact).
    const float inset = cfg.hitbox_inset;
    for (std::size_t i = 0; i < birds.size(); ++i) {
      b2BodyDef bd;
      bd.type = b2_dynamicBody;
      bd.fixedRotation = true;
      bd.gravityScale = 0.0f;
      bd.position = to_world(cfg.bird_x, cfg.bird_start_y);
      bd.userData.pointer = i;
      b2Body* b = worlds[i / kBirdsPerWorld]->world.CreateBody(&bd);
      add_box(b, 0.0f + inset, cfg.bird_width - inset, 0.0f + inset, cfg.bird_height - inset, kBirdCategory, 0, true);
      bodies[i] = b;
      birds[i].y = cfg.bird_start_y;
      birds[i].velocity = cfg.bird_start_velocity;
    }
    living.resize(birds.size());
    std::iota(living.begin(), living.end(), 0);
    world_alive.assign(worlds.size(), 0);
    for (std::size_t i = 0; i < birds.size(); ++i) ++world_alive[i / kBirdsPerWorld];
    for (std::size_t w = 0; w < worlds.size(); ++w) active.push_back(static_cast<int>(w));

    spawn(cfg.first_pipe_x);
    spawn(cfg.second_pipe_x);
    update_next_pipe();
  }

  // Static ground and ceiling, reaching far beyond the screen sideways.
  void add_fixed_bodies(b2World& world) {
    const float wide = 4.0f * (cfg.screen_width + cfg.spawn_x) * m_per_px;
    {
      b2BodyDef bd;
      b2Body* ground = world.CreateBody(&bd);
      // Top of the ground box at ground_y - ground_margin: the baseline's "bottom >= ground_y - 1".
      const float top = cfg.ground_y - cfg.ground_margin;
      const float depth = cfg.screen_height + cfg.pipe_length;
      add_box(ground, -wide, wide, top, top + depth, kGroundCategory, kTagGround, false);
    }
    if (cfg.ceiling_kills) {
      b2BodyDef bd;
      b2Body* ceiling = world.CreateBody(&bd);
      add_box(ceiling, -wide, wide, -cfg.screen_height - cfg.pipe_length, 0.0f, kCeilingCategory, kTagCeiling, false);
    }
  }

  b2Vec2 to_world(float x_px, float y_px) const { return b2Vec2(x_px * m_per_px, -y_px * m_per_px); }

  // A box covering [x0, x1] x [y0, y1] in pixels relative to the body's origin (screen axes). Box2D
  // rounds polygons with a skin of b2_polygonRadius; the core is shrunk by it so the rounded shape
  // matches the rectangle.
  void add_box(b2Body* body, float x0, float x1, float y0, float y1, std::uint16_t category, std::uintptr_t tag,
               bool sensor) {
    const float skin = b2_polygonRadius;
    const float hx = 0.5f * (x1 - x0) * m_per_px - skin;
    const float hy = 0.5f * (y1 - y0) * m_per_px - skin;
    b2PolygonShape box;
    box.SetAsBox(hx, hy, b2Vec2(0.5f * (x0 + x1) * m_per_px, -0.5f * (y0 + y1) * m_per_px), 0.0f);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.density = 0.0f;
    fd.isSensor = sensor;
    fd.filter.categoryBits = category;
    fd.filter.maskBits = category == kBirdCategory ? (kGroundCategory | kPipeCategory | kCeilingCategory) : kBirdCategory;
    fd.userData.pointer = tag;
    body->CreateFixture(&fd);
  }

  // Places a pipe pair (a kinematic body with two boxes, in every world with a living bird) at x with
  // the next gap of the sequence; bodies of pipes that left the screen are reused.
  void spawn(float x) {
    const int gap = draw.next();
    gaps.push_back(gap);
    for (int a : active) {
      World* w = worlds[static_cast<std::size_t>(a)].get();
      b2Body* body = nullptr;
      if (!w->parked.empty()) {
        body = w->parked.back();
        w->parked.pop_back();
        body->SetEnabled(true);
        body->SetTransform(to_world(x, static_cast<float>(gap)), 0.0f);
      } else {
        b2BodyDef bd;
        bd.type = b2_kinematicBody;
        bd.position = to_world(x, static_cast<float>(gap));
        body = w->world.CreateBody(&bd);
        // Upper pipe ends at the gap's top, the lower one starts pipe_gap below it.
        add_box(body, 0.0f, cfg.pipe_width, -cfg.pipe_length, 0.0f, kPipeCategory, kTagPipe, false);
        add_box(body, 0.0f, cfg.pipe_width, cfg.pipe_gap, cfg.pipe_gap + cfg.pipe_length, kPipeCategory, kTagPipe,
                false);
      }
      body->SetLinearVelocity(b2Vec2(-cfg.scroll_speed * v_per_px_frame, 0.0f));
      w->pipes.push_back(body);
    }
    Pipe p;
    p.state.x = x;
    p.state.gap_top = static_cast<float>(gap);
    pipes.push_back(p);
  }

  // The next pipe's two inputs are the same for every bird: computed once per frame.
  void update_next_pipe() {
    for (const Pipe& p : pipes) {
      if (p.state.passed) continue;
      const float h = cfg.obs_height_scale;
      // Pipes are passed in order, so no pass yet means the next pipe is the first one.
      const float lead = cfg.first_pipe_read_early && score == 0 ? cfg.scroll_speed : 0.0f;
      next_obs[0] = (p.state.x - lead) / cfg.obs_distance_scale - 0.5f;
      next_obs[1] = std::min(h, p.state.gap_top + 0.5f * cfg.pipe_gap) / h - 0.5f;
      return;
    }
    throw std::logic_error("FlappyGame: no pipe ahead");  // cannot happen: one always waits off screen
  }

  void observe(int i, float* out) const {
    const float h = cfg.obs_height_scale;
    out[0] = std::min(h, birds[static_cast<std::size_t>(i)].y) / h - 0.5f;
    out[1] = next_obs[0];
    out[2] = next_obs[1];
  }

  void step(const std::vector<std::uint8_t>& flap) {
    // 1. Velocities from the baseline's rules; Box2D integrates them.
    const float floor_y = cfg.ground_y - cfg.bird_height;
    for (int bird : living) {
      const auto i = static_cast<std::size_t>(bird);
      FlappyBird& b = birds[i];
      if (flap[i]) b.velocity = cfg.flap_velocity;
      else if (b.velocity < cfg.max_fall_velocity) b.velocity += cfg.gravity;
      // The baseline lands a bird on the ground instead of moving it through.
      const float dy = std::min(b.velocity, floor_y - b.y);
      bodies[i]->SetLinearVelocity(b2Vec2(0.0f, -dy * v_per_px_frame));
    }
    pre_x.clear();
    for (const Pipe& p : pipes) pre_x.push_back(p.state.x);

    // 2. Collide (on the positions before the move), then integrate. Sensors need no solver iterations.
    // A world whose birds are all dead is never stepped again: nothing in it can touch a living bird.
    // The pipes move alike in every world stepped; this frame's positions are read from the first one.
    const World& stepped = *worlds[static_cast<std::size_t>(active.front())];
    for (int a : active) worlds[static_cast<std::size_t>(a)]->world.Step(cfg.time_step, 1, 1);

    // 3. Deaths from the contacts of the collide phase; frame credit.
    bool any_died = false;
    for (int bird : living) {
      const auto i = static_cast<std::size_t>(bird);
      FlappyBird& b = birds[i];
      FlappyDeath death = FlappyDeath::None;
      for (b2ContactEdge* e = bodies[i]->GetContactList(); e; e = e->next) {
        if (!e->contact->IsTouching()) continue;
        b2Fixture* other = e->contact->GetFixtureA()->GetBody() == bodies[i] ? e->contact->GetFixtureB()
                                                                             : e->contact->GetFixtureA();
        const std::uintptr_t tag = other->GetUserData().pointer;
        FlappyDeath d = tag == kTagCeiling ? FlappyDeath::Ceiling : tag == kTagGround ? FlappyDeath::Ground : FlappyDeath::Pipe;
        // The baseline tests the top of the screen first, then the ground, then the pipes.
        if (death_rank(d) > death_rank(death)) death = d;
      }
      if (death != FlappyDeath::Ceiling) ++b.frames;
      if (death != FlappyDeath::None) {
        b.alive = false;
        b.death = death;
        b.death_frame = frame;
        any_died = true;
        --world_alive[i / kBirdsPerWorld];
        // The dead stay where they died (b.y, from before the step's move) and leave the world: a
        // disabled body would still be walked by every later step of its world.
        worlds[i / kBirdsPerWorld]->world.DestroyBody(bodies[i]);
        bodies[i] = nullptr;
      } else {
        b.y = -bodies[i]->GetPosition().y * cfg.pixels_per_meter;
      }
    }

    // 4. Pipes passed, on the positions before the move: the right edge reaches the birds' x.
    for (std::size_t k = 0; k < pipes.size(); ++k) {
      const float right = pre_x[k] + cfg.pipe_width;
      if (!pipes[k].state.passed && right <= cfg.bird_x && cfg.bird_x < right + cfg.scroll_speed) {
        pipes[k].state.passed = true;
        ++score;
        for (int bird : living)
          if (birds[static_cast<std::size_t>(bird)].alive) ++birds[static_cast<std::size_t>(bird)].pipes;
      }
    }
    // Fitness of the living and of this frame's dead, then the living list and the worlds still stepped.
    for (int bird : living) {
      FlappyBird& b = birds[static_cast<std::size_t>(bird)];
      b.fitness = b.frames * cfg.fitness_per_frame + b.pipes * cfg.fitness_per_pipe;
    }
    if (any_died) {
      living.erase(std::remove_if(living.begin(), living.end(),
                                  [&](int bird) { return !birds[static_cast<std::size_t>(bird)].alive; }),
                   living.end());
      active.erase(std::remove_if(active.begin(), active.end(),
                                  [&](int w) { return world_alive[static_cast<std::size_t>(w)] == 0; }),
                   active.end());
    }

    // 5. Pipes after the move (Box2D's positions, the same in every world stepped), new and leaving
    // ones (their bodies in the worlds still stepped).
    for (std::size_t k = 0; k < pipes.size(); ++k)
      pipes[k].state.x = stepped.pipes[k]->GetPosition().x * cfg.pixels_per_meter;
    if (!pipes.empty() && !pipes.front().spawned_next && pipes.front().state.x < cfg.spawn_trigger_x) {
      pipes.front().spawned_next = true;
      spawn(cfg.spawn_x);
    }
    if (!pipes.empty() && pipes.front().state.x < -cfg.pipe_width) {
      for (int a : active) {
        World* w = worlds[static_cast<std::size_t>(a)].get();
        w->pipes.front()->SetEnabled(false);
        w->parked.push_back(w->pipes.front());
        w->pipes.pop_front();
      }
      pipes.pop_front();
    }
    update_next_pipe();
    ++frame;
  }

  long long candidate_pairs() const {
    long long n = 0;
    for (const auto& w : worlds) n += w->counter.pairs;
    return n;
  }

  FlappyConfig cfg;
  std::vector<std::unique_ptr<World>> worlds;
  PipeDraw draw;
  std::vector<FlappyBird> birds;
  std::vector<b2Body*> bodies;  // bird i's body, in world i / kBirdsPerWorld; null once it died
  std::vector<int> living;      // the living birds, in order
  std::vector<int> world_alive; // living birds per world
  std::vector<int> active;      // the worlds with a living bird, in order: the only ones stepped
  std::deque<Pipe> pipes;
  std::vector<float> pre_x;
  std::vector<int> gaps;
  float m_per_px;
  float v_per_px_frame;  // m/s per px/frame
  float next_obs[2] = {0.0f, 0.0f};
  int frame = 0;
  int score = 0;
};

FlappyGame::FlappyGame(const FlappyConfig& cfg, int num_birds, std::uint64_t pipe_seed) {
  cfg.validate();
  require_in("FlappyGame.num_birds", num_birds, 1, 1000000);
  impl_ = std::make_unique<Impl>(cfg, num_birds, pipe_seed);
}

FlappyGame::~FlappyGame() = default;

const FlappyConfig& FlappyGame::config() const { return impl_->cfg; }
int FlappyGame::num_birds() const { return static_cast<int>(impl_->birds.size()); }
int FlappyGame::frame() const { return impl_->frame; }
int FlappyGame::alive() const { return static_cast<int>(impl_->living.size()); }
bool FlappyGame::done() const { return impl_->living.empty() || impl_->frame >= impl_->cfg.max_frames; }
int FlappyGame::score() const { return impl_->score; }

void FlappyGame::observe(int bird, float* out) const {
  if (bird < 0 || bird >= num_birds())
    throw std::out_of_range("FlappyGame::observe: bird " + std::to_string(bird) + " not in 0.." +
                            std::to_string(num_birds() - 1));
  impl_->observe(bird, out);
}

void FlappyGame::step(const std::vector<std::uint8_t>& flap) {
  if (done()) throw std::logic_error("FlappyGame::step: the game is over");
  if (flap.size() != impl_->birds.size())
    throw std::invalid_argument("FlappyGame::step: got " + std::to_string(flap.size()) + " actions for " +
                                std::to_string(impl_->birds.size()) + " birds");
  impl_->step(flap);
}

const FlappyBird& FlappyGame::bird(int i) const {
  if (i < 0 || i >= num_birds())
    throw std::out_of_range("FlappyGame::bird: " + std::to_string(i) + " not in 0.." + std::to_string(num_birds() - 1));
  return impl_->birds[static_cast<std::size_t>(i)];
}

std::vector<FlappyPipe> FlappyGame::pipes() const {
  std::vector<FlappyPipe> out;
  for (const auto& p : impl_->pipes) out.push_back(p.state);
  return out;
}

const std::vector<int>& FlappyGame::gap_history() const { return impl_->gaps; }

long long FlappyGame::candidate_pairs() const { return impl_->candidate_pairs(); }

int FlappyGame::birds_per_world() { return Impl::kBirdsPerWorld; }

}  // namespace anv1
