// The simulated NAO under hostile or unlucky conditions: who may connect (loopback unless allowed),
// peers that stall or idle (deadlines, eviction, a clear refusal when full), a loop that dies (it
// says so and closes its sockets) and a constructor that fails half-way (no descriptor leaks). One
// misbehaviour per test, each asserting the exception type, its message and a bound in time.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao/transport.hpp"
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "support/loopback_sim.hpp"
#include "support/sim_peers.hpp"

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

using anv1::test::closed_by_server;
using anv1::test::loopback;
using anv1::test::within;

std::string config_error(const SimServerConfig& c) {
  try {
    c.validate();
  } catch (const anv1::ConfigError& e) {
    return e.what();
  }
  return "no ConfigError";
}

// A raw peer that connects and sends the first `n` bytes of a header, then nothing.
TcpStream stalled_peer(const std::string& url, std::size_t n) {
  TcpStream t = TcpStream::connect(parse_url(url), 1000ms);
  MessageHeader h;
  h.type = MessageType::Call;
  t.write_all(encode_header(h).substr(0, n), Clock::now() + 1s);
  return t;
}

// The lowest two descriptor numbers free now.
std::pair<int, int> free_fds() {
  const int a = ::open("/dev/null", O_RDONLY | O_CLOEXEC), b = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  ::close(a);
  ::close(b);
  return {a, b};
}

}  // namespace

// ---- item 14: who may connect -------------------------------------------------------------------

TEST(SimListen, ANonLoopbackAddressNeedsAllowRemoteOrCredentials) {
  SimServerConfig c;
  c.listen = "tcp://0.0.0.0:9559";
  EXPECT_EQ(config_error(c),
            "SimServerConfig.listen must be a loopback address (127.0.0.1, ::1, localhost) unless remote clients are "
            "allowed or credentials required, got 'tcp://0.0.0.0:9559'");
  for (const char* host : {"tcp://[::]:1", "tcp://10.1.2.3:1", "tcp://nao.local:1"}) {
    c.listen = host;
    EXPECT_NE(config_error(c).find("must be a loopback address"), std::string::npos) << host;
  }
  c.listen = "tcp://0.0.0.0:9559";
  c.auth_user = "nao";  // half the credentials are none
  EXPECT_NE(config_error(c).find("must be a loopback address"), std::string::npos);
  c.auth_token = "secret";
  EXPECT_EQ(config_error(c), "no ConfigError");
  c = SimServerConfig{};
  c.listen = "tcp://0.0.0.0:9559";
  c.allow_remote = true;
  EXPECT_EQ(config_error(c), "no ConfigError");
  for (const char* host : {"tcp://127.0.0.1:1", "tcp://127.4.5.6:1", "tcp://[::1]:1", "tcp://localhost:1",
                           "tcp://[::ffff:127.0.0.1]:1"}) {
    c = SimServerConfig{};
    c.listen = host;
    EXPECT_EQ(config_error(c), "no ConfigError") << host;
  }
}

TEST(SimListen, AServerOnLoopbackSaysItServesThisMachineOnly) {
  KinematicBackend backend;
  SimServer server(backend, loopback());
  EXPECT_TRUE(server.loopback_only());
  SimServerConfig c = loopback();
  c.listen = "tcp://localhost:0";  // a name: what it resolves to is checked too
  SimServer by_name(backend, c);
  EXPECT_TRUE(by_name.loopback_only());
}

// ---- item 15: stalled and idle peers ------------------------------------------------------------

TEST(SimDeadlines, TheDeadlinesHaveRanges) {
  SimServerConfig c = loopback();
  c.read_timeout = 0ms;
  EXPECT_EQ(config_error(c), "SimServerConfig.read_timeout must be in 1..600000 ms, got 0 ms");
  c = loopback();
  c.idle_timeout = 3600001ms;
  EXPECT_EQ(config_error(c), "SimServerConfig.idle_timeout must be in 1..3600000 ms, got 3600001 ms");
}

TEST(SimDeadlines, PeersThatSendAFewHeaderBytesAreDroppedAfterTheReadTimeout) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.max_clients = 4;
  c.read_timeout = 300ms;
  SimServer server(backend, c);
  server.start();
  std::vector<TcpStream> stalled;
  for (int k = 0; k < 4; ++k) stalled.push_back(stalled_peer(server.url(), 4));
  ASSERT_TRUE(within(1s, [&] { return server.stats().connections == 4; }));
  // While they hold every place, a newcomer is told so at once, not left hanging.
  const auto t0 = Clock::now();
  try {
    Session s(server.url());
    ADD_FAILURE() << "a full server accepted a fifth client";
  } catch (const RemoteError& e) {
    EXPECT_NE(std::string(e.what()).find("anv1 nao sim is full: 4 clients are connected"), std::string::npos)
        << e.what();
  }
  EXPECT_LT(Clock::now() - t0, 250ms);
  EXPECT_EQ(server.stats().refused, 1u);
  // Then the stalled ones go, and everyone else gets in.
  for (auto& t : stalled) EXPECT_TRUE(closed_by_server(t, 2s));
  EXPECT_EQ(server.stats().dropped, 4u);
  Session s(server.url());
  EXPECT_EQ(s.services().size(), 4u);
}

TEST(SimDeadlines, AWholeHeaderWhoseBodyNeverComesIsDroppedToo) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.read_timeout = 200ms;
  SimServer server(backend, c);
  server.start();
  TcpStream t = TcpStream::connect(parse_url(server.url()), 1000ms);
  MessageHeader h;
  h.type = MessageType::Call;
  h.size = 100;  // announced, never sent
  t.write_all(encode_header(h), Clock::now() + 1s);
  const auto t0 = Clock::now();
  EXPECT_TRUE(closed_by_server(t, 2s));
  EXPECT_LT(Clock::now() - t0, 1s);
}

TEST(SimDeadlines, ANewcomerThatSaysNothingIsDropped) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.read_timeout = 200ms;
  SimServer server(backend, c);
  server.start();
  TcpStream t = TcpStream::connect(parse_url(server.url()), 1000ms);
  EXPECT_TRUE(closed_by_server(t, 2s));
  EXPECT_EQ(server.stats().dropped, 1u);
}

TEST(SimDeadlines, AnAuthenticatedClientMayIdleWhileThereIsRoom) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.read_timeout = 100ms;
  c.idle_timeout = 100ms;
  SimServer server(backend, c);
  server.start();
  Session s(server.url());
  std::this_thread::sleep_for(400ms);  // idle past both timeouts, but nobody needs its place
  EXPECT_EQ(s.services().size(), 4u);
  EXPECT_EQ(server.stats().dropped, 0u);
}

TEST(SimDeadlines, AFullServerGivesTheLongestIdlePlaceToANewcomer) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.max_clients = 1;
  c.idle_timeout = 200ms;
  SimServer server(backend, c);
  server.start();
  SessionOptions quick;
  quick.call_timeout = 2000ms;
  Session idle(server.url(), quick);
  // Idle for less than idle_timeout: the newcomer is refused.
  EXPECT_THROW(Session(server.url(), quick), RemoteError);
  std::this_thread::sleep_for(300ms);
  Session newcomer(server.url(), quick);  // takes the idle one's place
  EXPECT_EQ(newcomer.services().size(), 4u);
  EXPECT_THROW(idle.services(), NetworkError);
  EXPECT_EQ(server.stats().dropped, 1u);
}

// ---- item 16: a loop that dies, a constructor that fails ----------------------------------------

namespace {

// A backend that fails once armed, as a physics engine may.
struct BreakingBackend : KinematicBackend {
  std::atomic<bool> broken{false};
  void advance(double seconds) override {
    if (broken.load()) throw std::runtime_error("the backend broke");
    KinematicBackend::advance(seconds);
  }
};

}  // namespace

TEST(SimFailure, ALoopThatDiesSaysWhyAndClosesItsSockets) {
  BreakingBackend backend;
  SimServer server(backend, loopback());
  server.start();
  Session s(server.url());
  EXPECT_NO_THROW(server.check());
  backend.broken = true;
  bool reported = false;
  EXPECT_TRUE(within(2s, [&] {
    try {
      server.check();
    } catch (const std::runtime_error& e) {
      reported = std::string(e.what()) == "the backend broke";
      return true;
    }
    return false;
  }));
  EXPECT_TRUE(reported);
  // Clients see the end at once rather than a silent server.
  const auto t0 = Clock::now();
  EXPECT_THROW(s.services(), NetworkError);
  EXPECT_THROW(Session(server.url()), NetworkError);  // nobody listens any more
  EXPECT_LT(Clock::now() - t0, 1s);
}

TEST(SimFailure, AConstructorThatRunsOutOfDescriptorsLeaksNone) {
  KinematicBackend backend;
  const auto before = free_fds();
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_NOFILE, &old), 0);
  rlimit tight = old;
  tight.rlim_cur = static_cast<rlim_t>(before.second) + 1;  // two more descriptors; the server needs three
  ASSERT_EQ(::setrlimit(RLIMIT_NOFILE, &tight), 0);
  std::string what;
  try {
    SimServer server(backend, loopback());
  } catch (const NetworkError& e) {
    what = e.what();
  }
  ::setrlimit(RLIMIT_NOFILE, &old);
  EXPECT_NE(what.find("Too many open files"), std::string::npos) << what;
  EXPECT_EQ(free_fds(), before);  // whichever of socket and pipe it got is closed again
}
