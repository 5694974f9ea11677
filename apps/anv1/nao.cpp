// `anv1 nao probe URL` and `anv1 nao sim --listen URL`: talk to a NAO, or be one.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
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

namespace anv1::cli {

namespace {

struct NaoProbeOptions {
  std::string url;
  std::string out;  ///< PNG of one camera frame; empty: no frame saved
  std::string user, token;
  int timeout_ms = 5000;
  int resolution = 1;
  int color_space = 11;
  int camera = 0;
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
  std::string auth_user, auth_token;
};

// Library field -> flag, for probe.
const FlagNames kNaoProbeFlags = {
    {"CameraSettings.camera", "--camera"},
    {"CameraSettings.resolution", "--resolution"},
    {"CameraSettings.color_space", "--color-space"},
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
  // SessionOptions checks the same range, but in its own words (no ConfigError to name the flag by).
  require_in("--timeout", o.timeout_ms, 1, kMaxTimeoutMs);
  const nao::CameraSettings cam = probe_camera(o);
  if (!o.out.empty()) check_new_file(o.out, "--out", ".png");
  nao::ScopedInterrupt ctrl_c;
  nao::SessionOptions so;
  so.connect_timeout = so.call_timeout = std::chrono::milliseconds(o.timeout_ms);
  so.auth_user = o.user;
  so.auth_token = o.token;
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
  if (!o.out.empty()) {
    nao::VideoDevice video(session);
    nao::CameraSubscription sub(video, cam);  // released on every way out, Ctrl-C included
    Image frame = sub.frame();
    sub.release();
    write_png(frame, o.out);
    j["frame"] = {{"file", o.out}, {"width", frame.width}, {"height", frame.height}};
  }
  std::cout << j.dump(2) << std::endl;
  return j;
}

// Library field -> flag.
const FlagNames kNaoSimFlags = {
    {"SimServerConfig.listen", "--listen"},
    {"SimServerConfig.max_clients", "--max-clients"},
    {"SimServerConfig.time_scale", "--time-scale"},
};

// The server's settings, validated, and the values only the command takes.
nao::SimServerConfig sim_config(const NaoSimOptions& o) {
  nao::SimServerConfig sc;
  sc.listen = o.listen;
  sc.max_clients = o.max_clients;
  sc.time_scale = o.time_scale;
  sc.service_info_object_uid = !o.old_service_info;
  sc.auth_user = o.auth_user;
  sc.auth_token = o.auth_token;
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
  std::cout << nlohmann::json{{"listening", server.url()}, {"backend", o.backend}, {"start", o.start}, {"seed", o.seed}}.dump()
            << std::endl;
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
  std::cout << nlohmann::json{{"connections", st.connections}, {"calls", st.calls}, {"errors", st.errors},
                              {"subscribers_left", st.subscribers}}.dump()
            << std::endl;
}

}  // namespace

void setup_nao(CLI::App& root) {
  CLI::App* nao = root.add_subcommand("nao", "Talk to a NAO over NAOqi (probe), or serve a simulated one (sim)");
  nao->require_subcommand(1);

  auto p = std::make_shared<NaoProbeOptions>();
  CLI::App* probe = nao->add_subcommand(
      "probe", "Authenticate, list services, print HeadYaw and its limits (JSON on stdout), optionally save a frame");
  probe->add_option("url", p->url, "tcp://host:port of the robot, e.g. tcp://nao.local:9559")->required();
  probe->add_option("--out", p->out, "Save one camera frame to this new PNG file");
  probe->add_option("--user", p->user, "auth_user (NAOqi 2.9 / Pepper)");
  probe->add_option("--token", p->token, "auth_token (NAOqi 2.9 / Pepper)");
  probe->add_option("--timeout", p->timeout_ms,
                    "Connect and call timeout, ms; must be in 1.." + std::to_string(kMaxTimeoutMs))
      ->capture_default_str();
  // --help states what CameraSettings requires of each value.
  auto probe_help = [](const std::string& flag, const std::string& help, const std::function<void(NaoProbeOptions&)>& spoil) {
    return with_requirement(help, requirement_of(kNaoProbeFlags, flag, [&] {
                              NaoProbeOptions bad;
                              spoil(bad);
                              (void)probe_camera(bad);
                            }));
  };
  constexpr int kBad = std::numeric_limits<int>::min();
  probe->add_option("--resolution", p->resolution,
                    probe_help("--resolution", "NAOqi resolution of the saved frame", [](auto& b) { b.resolution = kBad; }))
      ->capture_default_str();
  probe->add_option("--color-space", p->color_space,
                    probe_help("--color-space", "NAOqi colour space of the saved frame", [](auto& b) { b.color_space = kBad; }))
      ->capture_default_str();
  probe->add_option("--camera", p->camera, probe_help("--camera", "Camera of the saved frame", [](auto& b) { b.camera = kBad; }))
      ->capture_default_str();
  probe->callback([p] { naming_flags(kNaoProbeFlags, [&] { run_nao_probe(*p); }); });

  auto s = std::make_shared<NaoSimOptions>();
  CLI::App* sim = nao->add_subcommand(
      "sim", "Serve the simulated head as a NAO (ServiceDirectory, ALMotion, ALVideoDevice) until Ctrl-C");
  // --help states what sim_config requires of each value.
  auto sim_help = [](const std::string& flag, const std::string& help,
                     const std::function<void(NaoSimOptions&)>& spoil) {
    return with_requirement(help, requirement_of(kNaoSimFlags, flag, [&] {
                              NaoSimOptions bad;
                              spoil(bad);
                              (void)sim_config(bad);
                            }));
  };
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  sim->add_option("--listen", s->listen,
                  "tcp://host:port to listen on; port 0 picks one (printed as JSON). Loopback only, unless "
                  "--allow-remote or --auth-user/--auth-token")
      ->capture_default_str();
  add_enum_option(*sim, "--backend", s->backend, "mujoco (the head world) or kinematic (no physics, a red disc)");
  add_enum_option(*sim, "--start", s->start, "Initial scene: the object's start cell (left, center, right; the other six for 2-DOF clients)");
  add_seed(*sim, s->seed);
  sim->add_option("--duration", s->duration,
                  sim_help("--duration", "Stop after this many seconds (0 = until Ctrl-C)", [](auto& b) { b.duration = kNaN; }))
      ->capture_default_str();
  sim->add_option("--max-clients", s->max_clients,
                  sim_help("--max-clients", "Concurrent connections",
                           [](auto& b) { b.max_clients = std::numeric_limits<int>::min(); }))
      ->capture_default_str();
  sim->add_option("--time-scale", s->time_scale,
                  sim_help("--time-scale", "Simulated seconds per real second (> 1: a faster head)",
                           [](auto& b) { b.time_scale = kNaN; }))
      ->capture_default_str();
  sim->add_flag("--old-service-info", s->old_service_info, "Send 6-field ServiceInfo, as NAOqi before 2.5");
  sim->add_flag("--allow-remote", s->allow_remote,
                "Allow a --listen address other than loopback without credentials (anyone on the network can "
                "then move the head)");
  sim->add_option("--auth-user", s->auth_user, "Require this auth_user");
  sim->add_option("--auth-token", s->auth_token, "Require this auth_token");
  sim->callback([s] { naming_flags(kNaoSimFlags, [&] { run_nao_sim(*s); }); });
}

}  // namespace anv1::cli
