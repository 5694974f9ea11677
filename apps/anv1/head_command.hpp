#pragma once
/// \file What the head commands (center, track, lifelong) share, written once: their common options
/// and the table rows that register and record them, the checks of the values only the CLI has, the
/// simulated head's and the robot's settings, ANv1's settings, the thread count, and the interrupt
/// handling of a robot run (Ctrl-C and SIGTERM release the camera, say where the run stopped and how to
/// resume, exit 130). Each command keeps only its own task, options and results.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "anv1/env/head_world.hpp"
#include "anv1/evolve/anv1_strategy.hpp"
#include "anv1/evolve/anv2_strategy.hpp"
#include "anv1/evolve/loop.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/scoped_interrupt.hpp"
#include "anv2_options.hpp"
#include "enums.hpp"
#include "option_table.hpp"
#include "run_folder.hpp"

namespace anv1::cli {

/// Most head change per move, degrees: about the camera's 47.64 deg view (square sim images), so that
/// one move cannot carry the object from one side of the view past the other.
inline constexpr double kHeadMaxIncrementDeg = 45.0;

/// The options every head command has (a command's struct derives from it and sets its defaults).
struct HeadOptions : Anv2Settings {
  std::string robot = "sim";       ///< "sim", tcp://host:port or tcps://host:port (a NAO, or `anv1 nao sim`)
  AnvKind algo = AnvKind::Anv1;    ///< --algo; a command past the paper sets its own default
  std::uint64_t seed = 1;
  int pop = 15;
  int hidden = 10;
  int generations = 50;            ///< --generations: the run gives up after this many
  int converge_count = 7;          ///< stop when this many reach the goal
  double increment_deg = 15.0;     ///< head change per move, degrees (radians in the robots' configs)
  Perception perception = Perception::LocNet;
  std::string model;               ///< LocNet card; empty = the shipped models/locnet.json
  int image_size = 64;             ///< simulator camera, pixels (square)
  int threads = 0;
  std::string out;
  std::string resume;
  bool quiet = false;              ///< nothing on stdout
  bool mpi = false;                ///< --mpi: spread each generation over the MPI job's ranks (not recorded)
  /// The robot's credentials (NAOqi 2.9, `anv1 nao sim --auth-user`). Never recorded: --resume takes
  /// them from its own command line.
  std::string auth_user, auth_token;
  /// --ca: the CA file a tcps:// robot's certificate must verify against. Not recorded either (a
  /// path of this machine): --resume takes it from its own command line.
  std::string ca_file;
  std::set<std::string> given;     ///< flags given on the command line (aliases as their flag)
  /// The sweep folder this run is one of (run_sweep sets it; not a flag): an interrupted run's line
  /// names it, since `--resume` continues the sweep, not one of its runs.
  std::string sweep;
};

/// Library field -> flag, for the fields every head command's configs have.
inline const std::vector<std::pair<std::string, std::string>> kHeadFields = {
    {"Anv1Config.population", "--pop"},       {"EvolutionConfig.max_generations", "--generations"},
    {"EvolutionConfig.threads", "--threads"},  {"ThreadPool.threads", "--threads"},
    {"HeadWorldConfig.width", "--image-size"}, {"HeadWorldConfig.height", "--image-size"}};

/// The table rows of HeadOptions' options, by flag; a command lists them in its --help order with
/// its own. `increment_help`, `converge_help` and `hidden_help` are the command's words.
template <class O>
OptionSpec<O> head_option(const std::string& flag, const std::string& help = "") {
  auto with_fields = [&](OptionSpec<O> s) {
    for (const auto& [field, f] : kHeadFields)
      if (f == flag) s.field(field);
    return s;
  };
  if (flag == "--robot") return option<O>(flag, "robot", &HeadOptions::robot, help).unprobed();
  if (flag == "--seed") return option<O>(flag, "seed", &HeadOptions::seed, "Random seed; the same seed gives the same run");
  if (flag == "--pop") return with_fields(option<O>(flag, "pop", &HeadOptions::pop, "Population size"));
  if (flag == "--hidden") return option<O>(flag, "hidden", &HeadOptions::hidden, help);
  if (flag == "--generations")
    return with_fields(option<O>(flag, "generations", &HeadOptions::generations,
                                 "Give up after this many generations (with --resume: the new limit)"))
        .sets_on_resume()
        .alias("--max-generations");
  if (flag == "--converge-count")
    return option<O>(flag, "converge_count", &HeadOptions::converge_count, help + "; must be in 1..pop").unprobed();
  if (flag == "--increment") return option<O>(flag, "increment_deg", &HeadOptions::increment_deg, help);
  if (flag == "--perception")
    return option<O>(flag, "perception", &HeadOptions::perception,
                     "locnet (the camera through LocNet) or oracle (sim ground truth)");
  if (flag == "--model")
    return option<O>(flag, "model", &HeadOptions::model, "LocNet model card (default: the shipped models/locnet.json)");
  if (flag == "--image-size")
    return with_fields(option<O>(flag, "image_size", &HeadOptions::image_size, "Simulated camera image side, pixels"));
  if (flag == "--threads") return with_fields(threads_option<O>(&HeadOptions::threads));
  if (flag == "--out") return option<O>(flag, "", &HeadOptions::out, help);
  if (flag == "--resume") return option<O>(flag, "", &HeadOptions::resume, help);
  if (flag == "--quiet") return quiet_option<O>(&HeadOptions::quiet);
  if (flag == "--mpi") return mpi_option<O>(&HeadOptions::mpi);
  if (flag == "--algo")
    return option<O>(flag, "algo", &HeadOptions::algo,
                     help.empty() ? "anv1 (the paper's) or anv2 (keeps searching; docs/anv2.md)" : help);
  if (flag.rfind("--anv2-", 0) == 0)
    return anv2_option<O>(flag, [](O& o) { o.algo = AnvKind::Anv2; });
  if (flag == "--auth-user")
    return option<O>(flag, "", &HeadOptions::auth_user,
                     "auth_user for --robot tcp://... (NAOqi 2.9 / Pepper, `anv1 nao sim --auth-user`)")
        .alias("--user");
  if (flag == "--auth-token")
    return option<O>(flag, "", &HeadOptions::auth_token, "auth_token for --robot tcp://... (never recorded)")
        .alias("--token");
  if (flag == "--ca")
    return option<O>(flag, "", &HeadOptions::ca_file,
                     "PEM CA file that a --robot tcps://... certificate must verify against (host name included); "
                     "without it tcps:// is encrypted but the robot is not verified")
        .field("SessionOptions.ca_file");
  throw std::logic_error("head_option: no head option " + flag);
}

/// Whether the run is on the simulated head (not a robot over the network).
inline bool is_sim(const HeadOptions& o) { return o.robot == "sim"; }

/// The checks of the values only the CLI has, in the library's words: --pop (Anv1Config.population)
/// first, then --robot's form, --ca (a readable file, with a tcps:// robot), --converge-count
/// in 1..pop, --increment in (0, kHeadMaxIncrementDeg] degrees, --mpi with a robot (refused: one robot
/// cannot be shared by ranks), and with --algo anv2 the ANv2 flags.
void check_head_values(const HeadOptions& o);

/// ANv1's settings shared by the head commands at population `pop`: a Royal Family of 4 (the paper's, at
/// population 15), fewer when the population is smaller. Not validated: the caller adds its own
/// settings, then validates.
Anv1Config head_strategy(int pop);

/// The strategy --algo names, on ANv1's settings `base` (validated by the caller): Anv1Strategy, or
/// Anv2Strategy with the ANv2 flags, comparing behaviours on `probes` (inputs x P); seeded with `seed`.
std::unique_ptr<Strategy> make_head_strategy(const HeadOptions& o, const Anv1Config& base, const MlpShape& shape,
                                             const Eigen::MatrixXf& probes, std::uint64_t seed);

/// Evaluation threads: on the simulated head min(--threads, pop) (more would only cost a MuJoCo world
/// and a LocNet each), after checking --threads as given; one robot evaluates one individual at a time.
int head_threads(const HeadOptions& o);

/// The loop's settings (validated): --seed, `threads`, --generations, and the stop rule `stop_when`,
/// described as "<converge-count> of <pop> <reached>".
EvolutionConfig head_evolution(const HeadOptions& o, int threads, std::function<bool(const Evaluation&)> stop_when,
                               const std::string& reached);

/// The simulated head's settings (validated): --image-size, --increment for HeadYaw and, with `pitch`,
/// HeadPitch (square images: a row spans the angle of a column).
HeadWorldConfig head_world_config(const HeadOptions& o, bool pitch);

/// The robot's settings (validated), with its credentials, its CA file and `cancel` ending its waits.
nao::NaoHeadConfig robot_config(const HeadOptions& o, bool pitch, const std::atomic<bool>* cancel);

/// The workers a head task evaluates on: how to make one (a simulated head, or the one robot), how many
/// at most, and the LocNet card they classify with ("" for oracle perception).
template <class Worker>
struct HeadWorkers {
  std::function<Worker()> factory;
  int max_workers = 1;
  std::string model_card;
};

/// Ctrl-C or SIGTERM stopped a robot run; what() is the one line for the user. Thrown out of the run,
/// so the robot's camera is released while it unwinds.
struct HeadInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A head command's run: on a robot, Ctrl-C and SIGTERM end waits (nao::InterruptedError) instead of
/// the process, so that the camera subscription is released as the run unwinds; the simulated head has
/// nothing to release.
class HeadRun {
 public:
  HeadRun(const std::string& command, const HeadOptions& o);
  /// The flag a robot's waits watch; null on the simulated head.
  const std::atomic<bool>* cancel() const { return ctrl_c_ ? &ctrl_c_->flag() : nullptr; }
  /// Runs `prepare` (connecting to the robot, loading the workers): an interrupt there leaves as
  /// HeadInterrupted "interrupted while connecting to URL; nothing was written".
  template <class F>
  auto connect(F prepare) -> decltype(prepare()) {
    try {
      return prepare();
    } catch (const nao::InterruptedError&) {
      throw HeadInterrupted("interrupted while connecting to " + robot_ + "; nothing was written");
    }
  }
  /// run_in_folder for `ev`: an interrupt leaves as HeadInterrupted with where the run stopped and the
  /// command that resumes it. A new run stopped before its first generation was saved loses its
  /// config.json (this command wrote it), so that the same command starts it again (a sweep's run:
  /// so that `--resume` of the sweep starts it again).
  nlohmann::json run(Evolution& ev, const RunFolder& folder, bool resumed, const RunReport& report);

 private:
  std::string command_, robot_;
  std::string again_;  ///< the unrecorded flags --resume needs again ("--auth-user/--auth-token, --ca")
  std::string sweep_;  ///< HeadOptions::sweep
  std::optional<nao::ScopedInterrupt> ctrl_c_;
};

/// Runs a head command's `command` under `table`'s flag names; a HeadInterrupted is printed as one line
/// and the process exits 130 (the shell's code for Ctrl-C) once the run has unwound.
void run_head_command(const FlagNames& flags, const std::function<void()>& command);

}  // namespace anv1::cli
