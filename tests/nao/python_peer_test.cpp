// Against the real libqi (PyPI qi 3.1.5, in .venv): the C++ client calls a libqi fake NAO, and the
// libqi client calls the C++ simulated NAO. These FAIL (never skip) when .venv is missing.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "anv1/nao/errors.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "support/test_certificates.hpp"

extern char** environ;

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

const std::string kPython = std::string(ANV1_SOURCE_DIR) + "/.venv/bin/python";
const std::string kPeers = std::string(ANV1_SOURCE_DIR) + "/tests/nao/peers/";

// A child process with pipes on stdin and stdout; killed (by its pid) and reaped on destruction.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, in[0], 0);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    int rc = posix_spawn(&pid_, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(in[0]);
    ::close(out[1]);
    stdin_ = in[1];
    stdout_ = out[0];
    if (rc != 0) {
      pid_ = -1;
      throw std::runtime_error("cannot start " + argv[0]);
    }
  }
  ~Child() {
    if (stdin_ >= 0) ::close(stdin_);
    if (pid_ > 0) {
      int status = 0;
      for (int k = 0; k < 100 && ::waitpid(pid_, &status, WNOHANG) == 0; ++k) std::this_thread::sleep_for(20ms);
      if (::waitpid(pid_, &status, WNOHANG) == 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
      }
    }
    ::close(stdout_);
  }
  // Everything the child writes until a newline (or EOF), waiting at most `timeout`.
  std::string read_line(std::chrono::milliseconds timeout) {
    std::string line;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      char c;
      if (::read(stdout_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }
  // The first line starting with `prefix` (libqi logs to stdout too), waiting at most `timeout`.
  std::string read_line_starting(const std::string& prefix, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::string line;
    while (std::chrono::steady_clock::now() < deadline) {
      line = read_line(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (line.rfind(prefix, 0) == 0) return line;
    }
    return line;
  }
  // Waits for the exit status (bounded); -1 on timeout.
  int wait_exit(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1, stdout_ = -1;
};

void require_venv() {
  ASSERT_TRUE(std::filesystem::exists(kPython))
      << kPython << " is missing: run tools/setup-python.sh (it installs the real libqi, PyPI qi 3.1.5)";
}

struct LibqiFake : ::testing::Test {
  std::unique_ptr<Child> child;
  std::string url, motion_url;
  void SetUp() override { start({}); }
  void start(const std::vector<std::string>& extra) {
    require_venv();
    if (HasFatalFailure()) return;
    std::vector<std::string> argv{kPython, kPeers + "fake_nao.py"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    child.reset();
    child = std::make_unique<Child>(argv);
    url = child->read_line_starting("tcp://", 20000ms);
    ASSERT_EQ(url.rfind("tcp://127.0.0.1:", 0), 0u) << "the libqi fake NAO did not start: '" << url << "'";
    motion_url = child->read_line_starting("tcp://", 5000ms);
  }
};

// The libqi fake NAO behind tls_front.py (Python's ssl serving the test CA's certificate for
// 127.0.0.1), since libqi's Python server cannot be given one: the C++ client speaks tcps:// to the
// front, and the qi protocol inside goes to real libqi.
struct LibqiFakeOverTls : LibqiFake {
  anv1::test::TestCertificates certs;
  std::unique_ptr<Child> front;
  std::string tls_url;
  void SetUp() override { start({}); }
  void start(const std::vector<std::string>& extra) {
    LibqiFake::start(extra);
    if (HasFatalFailure()) return;
    front.reset();
    front = std::make_unique<Child>(
        std::vector<std::string>{kPython, kPeers + "tls_front.py", url, certs.pem("server"), certs.key("server")});
    tls_url = front->read_line_starting("tcps://", 20000ms);
    ASSERT_EQ(tls_url.rfind("tcps://127.0.0.1:", 0), 0u) << "the TLS front did not start: '" << tls_url << "'";
  }
  SessionOptions verified() const {
    SessionOptions o;
    o.ca_file = certs.pem("ca");
    return o;
  }
};

}  // namespace

TEST_F(LibqiFakeOverTls, ClientVerifiesTheFrontAndCallsLibqiOverTls) {
  Session s(tls_url, verified());
  EXPECT_EQ(s.server_capabilities().find("__qi_auth_state")->to_int(), 3);  // libqi's own answer
  Motion motion(s);
  // libqi lists ALMotion at its own tcp:// endpoint, the directory's: reached through the front.
  EXPECT_EQ(motion.object().connection()->url().to_string(), tls_url);
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  motion.set_angles({"HeadYaw"}, {0.25}, 0.1);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 0.25, 1e-6);
  VideoDevice video(s);
  CameraSettings c;
  c.resolution = Resolution::QVGA;  // 320x240: a 230 KB reply, many TLS records
  CameraSubscription sub(video, c);
  anv1::Image img = sub.frame();
  ASSERT_EQ(img.width, 320);
  EXPECT_EQ(img.pixel(33, 44)[1], 44);
  sub.release();
  EXPECT_TRUE(video.object().call("getSubscribers", {}).items().empty());
}

TEST_F(LibqiFakeOverTls, AServiceAtAPlainEndpointOnlyIsNotReachedFromATlsSession) {
  start({"--split"});  // ALMotion in a second libqi session, at a tcp:// endpoint of its own
  Session s(tls_url, verified());
  try {
    Motion motion(s);
    FAIL() << "a tcps:// session went on over tcp://";
  } catch (const NetworkError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot reach service 'ALMotion' at any of its endpoints (none usable)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(VideoDevice(s).object().call("getSubscribers", {}));  // the directory's process: fine
}

TEST_F(LibqiFake, ClientAuthenticatesAndResolvesAgainstRealLibqi) {
  Session s(url);
  const Value* state = s.server_capabilities().find("__qi_auth_state");
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->to_int(), 3);
  std::vector<std::string> names;
  for (const auto& i : s.services()) names.push_back(i.name);
  EXPECT_EQ(names, (std::vector<std::string>{"ServiceDirectory", "ALMotion", "ALVideoDevice"}));
  ServiceInfo m = s.service("ALMotion");
  EXPECT_FALSE(m.object_uid.empty());  // libqi 4 sends the 7th field
  EXPECT_THROW(s.object("ALTextToSpeech"), NotFoundError);
}

TEST_F(LibqiFake, AServiceOnItsOwnEndpointIsReachedThere) {
  start({"--split"});
  ASSERT_NE(motion_url, url);
  Session s(url);
  ServiceInfo info = s.service("ALMotion");
  ASSERT_EQ(info.endpoints.size(), 1u);
  EXPECT_EQ(info.endpoints[0], motion_url);
  Motion motion(s);
  EXPECT_EQ(motion.object().connection()->url().to_string(), motion_url);  // a second connection
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  motion.set_angles({"HeadYaw"}, {-0.5}, 0.2);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), -0.5, 1e-6);
  VideoDevice video(s);  // still on the directory's process
  EXPECT_EQ(video.object().connection()->url().to_string(), url);
}

TEST_F(LibqiFake, ClientCallsEveryMotionMethod) {
  Session s(url);
  Motion motion(s);
  auto limits = motion.get_limits("HeadYaw");
  ASSERT_EQ(limits.size(), 1u);  // libqi sends these Python floats as d inside dynamics
  EXPECT_NEAR(limits[0].min, -2.0857, 1e-9);
  EXPECT_NEAR(limits[0].max_velocity, 8.26818, 1e-9);
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  motion.set_angles({"HeadYaw"}, {0.25}, 0.1);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 0.25, 1e-6);
  motion.change_angles({"HeadYaw"}, {0.5}, 0.1);
  auto both = motion.get_angles({"HeadYaw", "HeadPitch"}, false);
  EXPECT_NEAR(both[0], 0.75, 1e-6);
  EXPECT_NEAR(both[1], 0.0, 1e-6);
  Value log = motion.object().call("callLog", {});
  std::vector<std::string> calls;
  for (const auto& c : log.items()) calls.push_back(c.to_bytes());
  EXPECT_EQ(calls, (std::vector<std::string>{"getLimits", "setStiffnesses", "setAngles", "getAngles", "changeAngles",
                                             "getAngles"}));
}

TEST_F(LibqiFake, AnErrorReplyFromLibqiIsARemoteErrorWithTheMessage) {
  Session s(url);
  Motion motion(s);
  try {
    motion.get_limits("LeftKnee");
    FAIL();
  } catch (const RemoteError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown joint 'LeftKnee'"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(motion.get_angle("HeadYaw", true));
}

TEST_F(LibqiFake, ClientGetsCameraFramesAndReleasesTheSubscription) {
  Session s(url);
  VideoDevice video(s);
  for (ColorSpace cs : {ColorSpace::RGB, ColorSpace::BGR}) {
    CameraSettings c;
    c.resolution = Resolution::QQQVGA;  // 80x60
    c.color_space = cs;
    CameraSubscription sub(video, c);
    anv1::Image img = sub.frame();  // libqi sends ints as l and bytes as r inside the dynamic
    ASSERT_EQ(img.width, 80);
    ASSERT_EQ(img.height, 60);
    const std::uint8_t* p = img.pixel(33, 44);
    EXPECT_EQ(p[0], 33);
    EXPECT_EQ(p[1], 44);
    EXPECT_EQ(p[2], 7);
  }
  EXPECT_TRUE(video.object().call("getSubscribers", {}).items().empty());
}

TEST_F(LibqiFake, NaoHeadRunsAgainstRealLibqi) {
  NaoHeadConfig cfg;
  cfg.camera.resolution = Resolution::QQQVGA;
  cfg.yaw_increment = 0.1;
  {
    NaoHead head(url, cfg);
    head.reset(anv1::StartSide::Center, 0);
    head.apply(anv1::HeadCommand::MoveRight);
    EXPECT_NEAR(head.yaw(), -0.1, 1e-6);
    EXPECT_EQ(head.observe().width, 80);
  }
  Session s(url);
  EXPECT_TRUE(s.object("ALVideoDevice").call("getSubscribers", {}).items().empty());
}

// libqi's client (tests/nao/peers/libqi_client.py) against the simulator `cfg` serves: its one JSON line,
// with the checks both transports share (services, setAngles then getAngles, a frame, unsubscribe, the
// calls the server counted).
nlohmann::json libqi_client_against(const SimServerConfig& cfg) {
  KinematicBackend backend(0.0);
  SimServer server(backend, cfg);
  server.start();
  Child client({kPython, kPeers + "libqi_client.py", server.url()});
  std::string line = client.read_line_starting("{", 30000ms);
  EXPECT_EQ(client.wait_exit(10000ms), 0) << "libqi client failed: " << line;
  auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["services"], (nlohmann::json{"ALMotion", "ALVideoDevice", "ANV1Simulation", "ServiceDirectory"}));
  EXPECT_NEAR(j["yaw1"].get<double>(), 0.4, 0.011);  // setAngles, then getAngles
  EXPECT_EQ(j["image"], (nlohmann::json{80, 60, 3, 11, 80 * 60 * 3}));  // getImageRemote
  EXPECT_TRUE(j["unsubscribed"].get<bool>());
  EXPECT_EQ(server.stats().subscribers, 0);
  EXPECT_GE(server.stats().calls, 8u);
  return j;
}

TEST(LibqiClient, CallsTheSimulatedNao) {
  require_venv();
  if (HasFatalFailure()) return;
  SimServerConfig cfg;
  cfg.listen = "tcp://127.0.0.1:0";
  const nlohmann::json j = libqi_client_against(cfg);
  EXPECT_NEAR(j["yaw0"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(j["limits"][1].get<double>(), 2.0857, 1e-5);
  EXPECT_NE(j["error"].get<std::string>().find("'LeftKnee' is not a joint"), std::string::npos) << j.dump();
}

// libqi's client over TLS: it accepts the simulator's certificate without verifying it (libqi 3.1.5's
// default; the test CA's certificate is not in its trust store), then runs the same calls.
TEST(LibqiClient, CallsTheSimulatedNaoOverTls) {
  require_venv();
  if (HasFatalFailure()) return;
  anv1::test::TestCertificates certs;
  SimServerConfig cfg;
  cfg.listen = "tcps://127.0.0.1:0";
  cfg.cert_file = certs.pem("self_signed");
  cfg.key_file = certs.key("self_signed");
  (void)libqi_client_against(cfg);
}
