// NaoHead: HeadRobot over NAOqi.
#include "anv1/nao/nao_head.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <stdexcept>
#include <thread>

#include "anv1/nao/errors.hpp"
#include "anv1/nao_sim/sim.hpp"

namespace anv1::nao {

void NaoHeadConfig::validate() const {
  session.validate();
  camera.validate();
  auto in = [](double x, double lo, double hi, bool lo_open) { return (lo_open ? x > lo : x >= lo) && x <= hi; };
  if (joint.empty()) throw std::invalid_argument("NaoHeadConfig.joint must not be empty");
  if (!in(yaw_increment, 0.0, 1.0, true))
    throw std::invalid_argument("NaoHeadConfig.yaw_increment must be in (0, 1] rad, got " + std::to_string(yaw_increment));
  if (!in(fraction_max_speed, 0.0, 1.0, true))
    throw std::invalid_argument("NaoHeadConfig.fraction_max_speed must be in (0, 1], got " + std::to_string(fraction_max_speed));
  if (!in(stiffness, 0.0, 1.0, true))
    throw std::invalid_argument("NaoHeadConfig.stiffness must be in (0, 1], got " + std::to_string(stiffness));
  if (!std::isfinite(start_yaw) || std::abs(start_yaw) > 3.2)
    throw std::invalid_argument("NaoHeadConfig.start_yaw must be in [-3.2, 3.2] rad, got " + std::to_string(start_yaw));
  if (!in(settle_tolerance, 0.0, 0.5, true))
    throw std::invalid_argument("NaoHeadConfig.settle_tolerance must be in (0, 0.5] rad, got " + std::to_string(settle_tolerance));
  if (settle_timeout.count() < 1 || settle_timeout.count() > 60000)
    throw std::invalid_argument("NaoHeadConfig.settle_timeout must be in 1 .. 60000 ms, got " +
                                std::to_string(settle_timeout.count()));
  if (poll_interval.count() < 1 || poll_interval.count() > 1000)
    throw std::invalid_argument("NaoHeadConfig.poll_interval must be in 1 .. 1000 ms, got " +
                                std::to_string(poll_interval.count()));
}

namespace {
const NaoHeadConfig& validated(const NaoHeadConfig& c) {
  c.validate();
  return c;
}
}  // namespace

NaoHead::NaoHead(const std::string& url, NaoHeadConfig config, PlaceObject place_object)
    : config_(validated(config)), place_object_(std::move(place_object)), session_(url, config_.session),
      motion_(session_), video_(session_) {
  auto limits = motion_.get_limits(config_.joint);
  if (limits.size() != 1)
    throw ProtocolError("ALMotion.getLimits('" + config_.joint + "') gave " + std::to_string(limits.size()) +
                        " joints, expected 1");
  limits_ = limits.front();
  motion_.set_stiffnesses({config_.joint}, {config_.stiffness});
  if (config_.use_simulation_service) {
    try {
      simulation_.emplace(session_.object(kSimulationService));
    } catch (const NotFoundError&) {
      // A real robot: a person sets the scene up.
    }
  }
  camera_ = std::make_unique<CameraSubscription>(video_, config_.camera);
}

NaoHead::~NaoHead() = default;  // camera_ unsubscribes

double NaoHead::yaw() { return motion_.get_angle(config_.joint, /*use_sensors=*/true); }

Image NaoHead::observe() { return camera_->frame(); }

double NaoHead::move_to(double target) {
  target = std::clamp(target, limits_.min, limits_.max);
  motion_.set_angles({config_.joint}, {target}, config_.fraction_max_speed);
  const auto deadline = Clock::now() + config_.settle_timeout;
  double sensed = yaw();
  // Bounded in time (settle_timeout) and hence in count (timeout / poll_interval reads). A real
  // joint may stop a little short of its target; after the timeout the head is where it is.
  while (std::abs(sensed - target) > config_.settle_tolerance && Clock::now() < deadline) {
    if (config_.session.cancel && config_.session.cancel->load()) throw InterruptedError("waiting for the head interrupted");
    std::this_thread::sleep_for(config_.poll_interval);
    sensed = yaw();
  }
  return sensed;
}

void NaoHead::reset(StartSide start, std::uint64_t seed) {
  if (simulation_) {
    simulation_->call("resetScene", {Value(start_side_name(start)), Value(seed)});
    return;
  }
  move_to(config_.start_yaw);
  if (place_object_) place_object_(start);
}

std::optional<GroundTruth> NaoHead::ground_truth() {
  if (!simulation_) return std::nullopt;
  const Value truth = simulation_->call("groundTruth", {});
  const auto& f = truth.items();
  if (f.size() != 4) throw ProtocolError("ANV1Simulation.groundTruth: expected 4 fields, got " + std::to_string(f.size()));
  GroundTruth g;
  const std::int64_t cell = f[0].to_int();
  if (cell < 0 || cell >= kNumCells) throw ProtocolError("ANV1Simulation.groundTruth: cell " + std::to_string(cell));
  g.cell = static_cast<Cell>(cell);
  g.u = f[1].to_double();
  g.v = f[2].to_double();
  g.bearing = f[3].to_double();
  return g;
}

void NaoHead::apply(HeadCommand command) {
  if (command == HeadCommand::NoMovement) return;
  // As the paper: read the current angle, add the increment, send the new angle.
  const double current = yaw();
  const double step = command == HeadCommand::MoveLeft ? config_.yaw_increment : -config_.yaw_increment;
  move_to(current + step);
}

std::unique_ptr<HeadRobot> make_nao_head(const std::string& url, NaoHeadConfig config, PlaceObject place_object) {
  return std::make_unique<NaoHead>(url, std::move(config), std::move(place_object));
}

// ---------------------------------------------------------------------------------------------

namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_installed{false};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};
extern "C" void on_sigint(int) { g_interrupted.store(true); }
}  // namespace

ScopedInterrupt::ScopedInterrupt() {
  if (g_installed.exchange(true)) throw std::logic_error("ScopedInterrupt: one at a time");
  g_interrupted.store(false);
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking poll returns EINTR and rechecks the flag
  ::sigaction(SIGINT, &sa, &g_previous_int);
  ::sigaction(SIGTERM, &sa, &g_previous_term);
}

ScopedInterrupt::~ScopedInterrupt() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
  g_installed.store(false);
}

const std::atomic<bool>& ScopedInterrupt::flag() const { return g_interrupted; }

}  // namespace anv1::nao
