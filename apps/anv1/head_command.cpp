#include "head_command.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "anv1/core/angles.hpp"
#include "anv1/core/cell.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "cli.hpp"

namespace anv1::cli {

namespace {

// What the head is left doing, for the interrupted line: NaoHead's destructor unsubscribes the camera
// and leaves the stiffness on, so the head does not drop.
constexpr const char* kHeadLeft = "the camera is released; HeadYaw stays stiff at its last commanded angle";

double radians(double deg) { return deg * kPi / 180.0; }

}  // namespace

void check_head_values(const HeadOptions& o) {
  head_strategy(o.pop).validate();  // --pop first: --converge-count's range depends on it
  require(is_sim(o) || o.robot.rfind("tcp://", 0) == 0 || o.robot.rfind("tcps://", 0) == 0, "--robot",
          "sim, tcp://host:port or tcps://host:port", "'" + o.robot + "'");
  if (!is_sim(o)) check_robot_url("--robot", o.robot);
  if (!o.ca_file.empty()) check_ca_file(o.ca_file, o.robot, "--robot");
  require_in("--converge-count", o.converge_count, 1, std::max(o.pop, 1));
  // Degrees here, radians in the robots' configs (which allow up to 1 rad): the one check of the flag.
  require(o.increment_deg > 0.0 && o.increment_deg <= kHeadMaxIncrementDeg, "--increment",
          "in (0, " + format_number(kHeadMaxIncrementDeg) + "] degrees", format_number(o.increment_deg));
  if (o.mpi && !is_sim(o))
    throw UsageError("--mpi with --robot " + o.robot + ": one robot cannot be shared by ranks; run it without --mpi");
  if (o.algo == AnvKind::Anv2) (void)anv2_config(head_strategy(o.pop), o, one_hot_probes(kNumCells));
}

Anv1Config head_strategy(int pop) {
  Anv1Config c;
  c.population = pop;
  c.royal_family = std::min(4, std::max(pop, 1) - 1);  // max: no overflow for a bad --pop, which validate refuses
  return c;
}

std::unique_ptr<Strategy> make_head_strategy(const HeadOptions& o, const Anv1Config& base, const MlpShape& shape,
                                             const Eigen::MatrixXf& probes, std::uint64_t seed) {
  if (o.algo == AnvKind::Anv1) return std::make_unique<Anv1Strategy>(base, shape, seed);
  return std::make_unique<Anv2Strategy>(anv2_config(base, o, probes), shape, seed);
}

int head_threads(const HeadOptions& o) {
  if (!is_sim(o)) return 1;
  const int resolved = resolve_threads(o.threads);
  EvolutionConfig as_given;  // --threads' range holds as given, before the cap at the population
  as_given.threads = resolved;
  as_given.validate();
  return std::min(resolved, std::max(o.pop, 1));
}

EvolutionConfig head_evolution(const HeadOptions& o, int threads, std::function<bool(const Evaluation&)> stop_when,
                               const std::string& reached) {
  EvolutionConfig ec;
  ec.seed = o.seed;
  ec.threads = threads;
  ec.max_generations = o.generations;
  ec.stop_when = std::move(stop_when);
  ec.stop_when_description = std::to_string(o.converge_count) + " of " + std::to_string(o.pop) + " " + reached;
  ec.validate();
  return ec;
}

HeadWorldConfig head_world_config(const HeadOptions& o, bool pitch) {
  HeadWorldConfig hc;
  hc.width = hc.height = o.image_size;
  hc.yaw_increment = radians(o.increment_deg);
  if (pitch) hc.pitch_increment = hc.yaw_increment;
  hc.validate();
  return hc;
}

nao::NaoHeadConfig robot_config(const HeadOptions& o, bool pitch, const std::atomic<bool>* cancel) {
  nao::NaoHeadConfig nc;
  nc.yaw_increment = radians(o.increment_deg);
  nc.control_pitch = pitch;
  nc.pitch_increment = nc.yaw_increment;
  nc.session.auth_user = o.auth_user;
  nc.session.auth_token = o.auth_token;
  nc.session.ca_file = o.ca_file;
  nc.session.cancel = cancel;
  nc.validate();
  return nc;
}

HeadRun::HeadRun(const std::string& command, const HeadOptions& o)
    : command_(command), robot_(o.robot), sweep_(o.sweep) {
  const bool login = !o.auth_user.empty() || !o.auth_token.empty();
  if (login) again_ = "--auth-user/--auth-token";
  if (!o.ca_file.empty()) again_ += std::string(login ? ", " : "") + "--ca";
  if (!is_sim(o)) ctrl_c_.emplace();
}

nlohmann::json HeadRun::run(Evolution& ev, const RunFolder& folder, bool resumed, const RunReport& report) {
  try {
    return run_in_folder(ev, folder, report, command_);
  } catch (const nao::InterruptedError&) {
    const int saved = static_cast<int>(ev.history().size());
    const std::string resume = "resume with: anv1 " + command_ + " --resume " +
                               (sweep_.empty() ? folder.dir.string() : sweep_) +
                               (again_.empty() ? "" : " (and " + again_ + ")");
    if (ev.done())
      throw HeadInterrupted("interrupted in the closing check after generation " + std::to_string(saved) + "; " +
                            resume + "; " + kHeadLeft);
    if (saved == 0 && !resumed) {
      std::error_code ec;
      std::filesystem::remove(folder.dir / "config.json", ec);
      const std::string again = sweep_.empty() ? "run the same command to start again" : resume;
      throw HeadInterrupted("interrupted at generation 1, before any was saved; " + again + "; " + kHeadLeft);
    }
    throw HeadInterrupted("interrupted at generation " + std::to_string(saved + 1) + " (" + std::to_string(saved) +
                          " saved); " + resume + "; " + kHeadLeft);
  }
}

void run_head_command(const FlagNames& flags, const std::function<void()>& command) {
  try {
    naming_flags(flags, command);
  } catch (const HeadInterrupted& e) {
    // The run has unwound, so the robot is released. 130 is the shell's code for Ctrl-C, which main's
    // mapping of exceptions (to 1 and 2) lacks; nothing of main's is left to do.
    std::fprintf(stderr, "anv1: %s\n", e.what());
    std::fflush(stderr);
    std::exit(130);
  }
}

}  // namespace anv1::cli
