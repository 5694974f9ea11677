// `anv1 nao probe URL` and `anv1 nao sim --listen URL`: talk to a NAO, or be one.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <set>
#include <thread>

#include "anv1/core/validate.hpp"
#include "anv1/imageio.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao_sim/head_world_backend.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao_sim/sim.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "enums.hpp"
#include "option_table.hpp"

namespace anv1::cli {

namespace {

struct NaoProbeOptions {
  std::string url;
  std::string png;  ///< PNG of one camera frame; empty: no frame saved
  std::string user, token;
  std::string ca;  ///< CA file a tcps:// robot must verify against; empty: not verified
  bool quiet = false;
  int timeout_ms = 5000;
  int resolution = 1;
  int color_space = 11;
  int camera = 0;
  std::set<std::string> given;
};

/// What `anv1 nao sim` simulates.
enum class SimBackendKind {
  Mujoco,    ///< the MuJoCo head world
  Kinematic  ///< no physics, a red disc
};
NLOHMANN_JSON_SERIALIZE_ENUM(SimBackendKind, {{SimBackendKind::Mujoco, "mujoco"}, {SimBackendKind::Kinematic, "kinematic"}})

}  // namespace

template <>
struct EnumNames<SimBackendKind> {
  static constexpr SimBackendKind values[] = {SimBackendKind::Mujoco, SimBackendKind::Kinematic};
};

namespace {

// Most --timeout (ms) and --duration (s): the values only the command takes.
constexpr int kMaxTimeoutMs = 600000;
constexpr double kMaxDurationS = 1e7;

struct NaoSimOptions {
  std::string listen = "tcp://127.0.0.1:9559";
  SimBackendKind backend = SimBackendKind::Mujoco;
  StartSide start = StartSide::Center;
  std::uint64_t seed = 1;
  double duration = 0.0;  ///< seconds; 0 = until Ctrl-C
  double time_scale = 1.0;
  int max_clients = 16;
  bool old_service_info = false;
  bool allow_remote = false;  ///< serve a non-loopback --listen without credentials
  bool quiet = false;
  std::string auth_user, auth_token;
  std::string cert, key;  ///< tcps://: the certificate served and its private key
  std::set<std::string> given;
};

// The camera settings probe asks for, validated.
nao::CameraSettings probe_camera(const NaoProbeOptions& o) {
  nao::CameraSettings cam;
  cam.name = "anv1_probe";
  cam.camera = o.camera;
  cam.resolution = static_cast<nao::Resolution>(o.resolution);
  cam.color_space = static_cast<nao::ColorSpace>(o.color_space);
  cam.validate();
  return cam;
}

// Probes a robot: prints one JSON object on stdout.
nlohmann::json run_nao_probe(const NaoProbeOptions& o) {
  // Validate everything before touching the network or the disk.
  check_robot_url("URL", o.url);
  if (!o.ca.empty()) check_ca_file(o.ca, o.url, "URL");
  // SessionOptions checks the same range, but in its own words (no ConfigError to name the flag by).
  require_in("--timeout", o.timeout_ms, 1, kMaxTimeoutMs);
  const nao::CameraSettings cam = probe_camera(o);
  if (!o.png.empty()) check_new_file(o.png, "--png", ".png");
  nao::ScopedInterrupt ctrl_c;
  nao::SessionOptions so;
  so.connect_timeout = so.call_timeout = std::chrono::milliseconds(o.timeout_ms);
  so.auth_user = o.user;
  so.auth_token = o.token;
  so.ca_file = o.ca;
  so.cancel = &ctrl_c.flag();
  nao::Session session(o.url, so);
  nlohmann::json j;
  j["url"] = o.url;
  j["services"] = nlohmann::json::array();
  for (const auto& s : session.services())
    j["services"].push_back({{"name", s.name}, {"id", s.service_id}, {"endpoints", s.endpoints}});
  nao::Motion motion(session);
  auto limits = motion.get_limits("HeadYaw").at(0);
  j["HeadYaw"] = {{"angle", motion.get_angle("HeadYaw", true)},
                  {"min", limits.min},
                  {"max", limits.max},
                  {"max_velocity", limits.max_velocity}};
  if (!o.png.empty()) {
    nao::VideoDevice video(session);
    nao::CameraSubscription sub(video, cam);  // released on every way out, Ctrl-C included
    Image frame = sub.frame();
    sub.release();
    write_png(frame, o.png);
    j["frame"] = {{"file", o.png}, {"width", frame.width}, {"height", frame.height}};
  }
  print_result(o.quiet, j);
  return j;
}

// The server's settings, validated, and the values only the command takes.
nao::SimServerConfig sim_config(const NaoSimOptions& o) {
  nao::SimServerConfig sc;
  sc.listen = o.listen;
  sc.max_clients = o.max_clients;
  sc.time_scale = o.time_scale;
  sc.service_info_object_uid = !o.old_service_info;
  sc.auth_user = o.auth_user;
  sc.auth_token = o.auth_token;
  sc.cert_file = o.cert;
  sc.key_file = o.key;
  sc.allow_remote = o.allow_remote;
  sc.validate();
  require_in("--duration", o.duration, 0.0, kMaxDurationS);
  if (o.auth_user.empty() != o.auth_token.empty()) throw UsageError("--auth-user and --auth-token go together");
  if (o.backend == SimBackendKind::Kinematic && !is_middle_row(o.start))
    throw UsageError(std::string("--start ") + start_side_name(o.start) +
                     " needs --backend mujoco: the kinematic backend's view has the middle row only");
  return sc;
}

// Serves a simulated NAO until Ctrl-C / SIGTERM or --duration.
void run_nao_sim(const NaoSimOptions& o) {
  const nao::SimServerConfig sc = sim_config(o);
  std::unique_ptr<nao::SimBackend> backend;
  if (o.backend == SimBackendKind::Mujoco)
    backend = std::make_unique<nao::HeadWorldBackend>();
  else
    backend = std::make_unique<nao::KinematicBackend>();
  backend->reset_scene(o.start, o.seed);
  nao::ScopedInterrupt stop;
  nao::SimServer server(*backend, sc);
  if (!server.loopback_only())  // allowed by --allow-remote or credentials, but never silently
    std::fprintf(stderr, "anv1: warning: %s is reachable from other machines%s\n", server.url().c_str(),
                 sc.auth_user.empty() ? " without authentication: anyone there can move the head and read the camera"
                                      : "; clients must authenticate with the --auth-user and --auth-token given");
  print_result(o.quiet, {{"listening", server.url()}, {"backend", o.backend}, {"start", o.start}, {"seed", o.seed}});
  if (o.duration > 0.0) {
    server.start();
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.duration);
    while (std::chrono::steady_clock::now() < end && !stop.raised()) {
      server.check();  // a loop that died is a failure, not a quiet end
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    server.stop();
    server.check();
  } else {
    server.run(stop.flag());
  }
  auto st = server.stats();
  print_result(o.quiet, {{"connections", st.connections},
                         {"calls", st.calls},
                         {"errors", st.errors},
                         {"subscribers_left", st.subscribers}});
}

const OptionTable<NaoProbeOptions>& probe_table() {
  using O = NaoProbeOptions;
  static const OptionTable<O> table(
      {option<O>("url", "", &O::url,
                 "tcp://host:port of the robot, e.g. tcp://nao.local:9559, or tcps://host:port (TLS, NAOqi 2.9: "
                 "tcps://pepper.local:9503)")
           .require(),
       option<O>("--png", "", &O::png, "Save one camera frame to this new PNG file").alias("--out"),
       option<O>("--auth-user", "", &O::user, "auth_user (NAOqi 2.9 / Pepper)").alias("--user"),
       option<O>("--auth-token", "", &O::token, "auth_token (NAOqi 2.9 / Pepper; never recorded)").alias("--token"),
       option<O>("--ca", "", &O::ca,
                 "PEM CA file that a tcps:// robot's certificate must verify against (host name included); without "
                 "it tcps:// is encrypted but the robot is not verified")
           .field("SessionOptions.ca_file"),
       option<O>("--timeout", "", &O::timeout_ms, "Connect and call timeout, ms"),
       option<O>("--resolution", "", &O::resolution, "NAOqi resolution of the saved frame").field("CameraSettings.resolution"),
       option<O>("--color-space", "", &O::color_space, "NAOqi colour space of the saved frame")
           .field("CameraSettings.color_space"),
       option<O>("--camera", "", &O::camera, "Camera of the saved frame").field("CameraSettings.camera"),
       quiet_option<O>(&O::quiet)},
      [](const O& o) {
        require_in("--timeout", o.timeout_ms, 1, kMaxTimeoutMs);
        (void)probe_camera(o);
      });
  return table;
}

const OptionTable<NaoSimOptions>& sim_table() {
  using O = NaoSimOptions;
  static const OptionTable<O> table(
      {option<O>("--listen", "", &O::listen,
                 "tcp://host:port to listen on, or tcps://host:port (TLS, with --cert and --key); port 0 picks one "
                 "(printed as JSON). Loopback only, unless --allow-remote or --auth-user/--auth-token")
           .field("SimServerConfig.listen")
           .unprobed(),
       option<O>("--backend", "", &O::backend, "mujoco (the head world) or kinematic (no physics, a red disc)"),
       option<O>("--start", "", &O::start,
                 "Initial scene: the object's start cell (left, center, right; the other six for 2-DOF clients)"),
       option<O>("--seed", "", &O::seed, "Random seed of the scene"),
       option<O>("--duration", "", &O::duration, "Stop after this many seconds (0 = until Ctrl-C)"),
       option<O>("--max-clients", "", &O::max_clients, "Concurrent connections").field("SimServerConfig.max_clients"),
       option<O>("--time-scale", "", &O::time_scale, "Simulated seconds per real second (> 1: a faster head)")
           .field("SimServerConfig.time_scale"),
       option<O>("--old-service-info", "", &O::old_service_info, "Send 6-field ServiceInfo, as NAOqi before 2.5"),
       option<O>("--allow-remote", "", &O::allow_remote,
                 "Allow a --listen address other than loopback without credentials (anyone on the network can "
                 "then move the head)"),
       option<O>("--auth-user", "", &O::auth_user, "Require this auth_user"),
       option<O>("--auth-token", "", &O::auth_token, "Require this auth_token"),
       option<O>("--cert", "", &O::cert, "PEM certificate (chain) to serve a tcps:// --listen with")
           .field("SimServerConfig.cert_file"),
       option<O>("--key", "", &O::key, "PEM private key of --cert").field("SimServerConfig.key_file"),
       option<O>("--quiet", "", &O::quiet, "Print nothing on stdout (the listening and closing lines)")},
      [](const O& o) { (void)sim_config(o); });
  return table;
}

}  // namespace

void setup_nao(CLI::App& root) {
  CLI::App* nao = root.add_subcommand("nao", "Talk to a NAO over NAOqi (probe), or serve a simulated one (sim)");
  nao->require_subcommand(1);
  add_table_command<NaoProbeOptions>(
      *nao, "probe", "Authenticate, list services, print HeadYaw and its limits (JSON on stdout), optionally save a frame",
      probe_table(), [](const NaoProbeOptions& o) { run_nao_probe(o); });
  add_table_command<NaoSimOptions>(
      *nao, "sim", "Serve the simulated head as a NAO (ServiceDirectory, ALMotion, ALVideoDevice) until Ctrl-C",
      sim_table(), run_nao_sim);
}

}  // namespace anv1::cli
