// The simulated NAO under load and abuse from some of its clients: peers that ask for frames and never
// read them, clients killed with their camera subscriptions open, and password guessing. One
// misbehaviour per test, each asserting what the other clients see, the server's counters and a bound
// in time.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/reply.hpp"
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

// A peer speaking the wire format by hand, so that it can do what no Session does: stop reading.
struct RawPeer {
  TcpStream t;
  std::uint32_t next_id = 1;

  explicit RawPeer(const std::string& url) : t(TcpStream::connect(parse_url(url), 1000ms)) {}

  void call(std::uint32_t service, std::uint32_t action, std::string body) {
    Message m;
    m.header.id = next_id++;
    m.header.type = MessageType::Call;
    m.header.service = service;
    m.header.object = service == kServiceServer ? 0 : kMainObject;
    m.header.action = action;
    m.body = std::move(body);
    t.write_all(encode_message(m), Clock::now() + 2s);
  }
  Message reply() { return t.read_message(Clock::now() + 3s, 1u << 24); }

  // authenticate with these credentials (none when empty); the reply's auth state.
  Message authenticate(const std::string& user = "", const std::string& token = "") {
    std::vector<std::pair<Value, Value>> entries;
    if (!user.empty()) entries.emplace_back(Value(kAuthUserKey), Value::dynamic(Value(user)));
    if (!token.empty()) entries.emplace_back(Value(kAuthTokenKey), Value::dynamic(Value(token)));
    call(kServiceServer, kActionAuthenticate,
         encode(Value::map(Type::of(Type::Kind::String), Type::of(Type::Kind::Dynamic), std::move(entries)),
                Type::parse("{sm}")));
    return reply();
  }

  // subscribeCamera at VGA RGB; the handle.
  std::string subscribe(const std::string& name) {
    call(3, 150, encode(Value::tuple({Value(name), Value(0), Value(2), Value(11), Value(5)}), Type::parse("(siiii)")));
    return decode_reply(reply(), Type::parse("s")).to_bytes();
  }

};

// What a well-behaved client saw: its slowest call (connecting, authenticating and subscribing count as
// one) and its whole time.
struct ClientTimes {
  double slowest_call = 0.0, total = 0.0;
};

// A well-behaved client: connects, subscribes, takes `frames` frames.
ClientTimes well_behaved(const std::string& url, const std::string& name, int frames) {
  ClientTimes t;
  const auto start = Clock::now();
  auto lap = start;
  const auto call_done = [&] {
    const auto now = Clock::now();
    t.slowest_call = std::max(t.slowest_call, std::chrono::duration<double>(now - lap).count());
    lap = now;
  };
  SessionOptions o;
  o.call_timeout = 20000ms;
  Session s(url, o);
  VideoDevice video(s);
  CameraSettings cam;
  cam.name = name;
  CameraSubscription sub(video, cam);
  call_done();
  for (int i = 0; i < frames; ++i) {
    (void)sub.frame();
    call_done();
  }
  t.total = std::chrono::duration<double>(Clock::now() - start).count();
  return t;
}

// A server that wants auth_user "nao" and auth_token "secret".
SimServerConfig with_credentials() {
  SimServerConfig c = loopback();
  c.auth_user = "nao";
  c.auth_token = "secret";
  return c;
}

std::string auth_state_of(const Message& reply) {
  const CapabilityMap caps = decode_capability_map(reply.body);
  const Value* state = caps.find(kAuthStateKey);
  return state ? std::to_string(state->to_int()) : "none";
}

}  // namespace

// N peers each ask for 40 VGA frames (37 MB) and read none; M well-behaved clients make calls
// meanwhile. The loop never waits on a stalled peer, so every call of the others finishes within a
// bound far below write_timeout, and the stalled peers are dropped once write_timeout passes.
TEST(SimLoad, PeersThatNeverReadTheirFramesDoNotSlowTheOthers) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.write_timeout = 1500ms;
  c.max_subscribers = 16;
  SimServer server(backend, c);
  server.start();
  constexpr int kStalled = 6, kClients = 4, kCalls = 25;
  std::vector<std::unique_ptr<RawPeer>> stalled;
  for (int k = 0; k < kStalled; ++k) {
    auto p = std::make_unique<RawPeer>(server.url());
    ASSERT_EQ(p->authenticate().header.type, MessageType::Reply);
    const std::string handle = p->subscribe("stalled" + std::to_string(k));
    for (int f = 0; f < 40; ++f) p->call(3, 151, encode(Value::tuple({Value(handle)}), Type::parse("(s)")));
    stalled.push_back(std::move(p));
  }
  std::vector<ClientTimes> times(kClients);
  std::vector<std::string> failed(kClients);
  std::vector<std::thread> threads;
  for (int k = 0; k < kClients; ++k)
    threads.emplace_back([&, k] {
      try {
        times[static_cast<std::size_t>(k)] = well_behaved(server.url(), "client" + std::to_string(k), kCalls);
      } catch (const std::exception& e) {
        failed[static_cast<std::size_t>(k)] = e.what();
      }
    });
  for (auto& t : threads) t.join();
  for (const std::string& f : failed) EXPECT_EQ(f, "");
  double slowest = 0.0, longest = 0.0;
  for (const ClientTimes& t : times) {
    slowest = std::max(slowest, t.slowest_call);
    longest = std::max(longest, t.total);
  }
  std::printf("[ sim load ] %d stalled readers, %d clients x %d frames: slowest call %.3f s, slowest client %.3f s\n",
              kStalled, kClients, kCalls, slowest, longest);
  // Before the queue, the loop blocked write_timeout (1.5 s here) in each stalled peer's send in turn:
  // a call then waited up to 6 x 1.5 s and a client's 25 frames at least that. The bounds sit far
  // below it and far above a sanitized build under a parallel ctest (1.07 s for a client there).
  EXPECT_LT(slowest, 0.5);
  EXPECT_LT(longest, 3.0);
  // The stalled peers go once their reply has made no progress for write_timeout, and their
  // subscriptions with them.
  EXPECT_TRUE(within(4s, [&] { return server.stats().dropped >= static_cast<std::uint64_t>(kStalled + kClients); }))
      << server.stats().dropped;
  EXPECT_TRUE(within(1s, [&] { return server.stats().subscribers == 0; })) << server.stats().subscribers;
}

TEST(SimLoad, ASubscriptionEndsWithTheConnectionThatMadeIt) {
  KinematicBackend backend;
  SimServerConfig c = loopback();
  c.max_subscribers = 2;
  SimServer server(backend, c);
  server.start();
  // Two clients subscribe and vanish without unsubscribing (as a SIGKILLed run does).
  for (int k = 0; k < 2; ++k) {
    RawPeer p(server.url());
    ASSERT_EQ(p.authenticate().header.type, MessageType::Reply);
    (void)p.subscribe("killed" + std::to_string(k));
  }
  EXPECT_TRUE(within(1s, [&] { return server.stats().subscribers == 0; })) << server.stats().subscribers;
  // A newcomer finds both places free.
  Session s(server.url());
  VideoDevice video(s);
  CameraSettings cam;
  cam.name = "after";
  CameraSubscription a(video, cam), b(video, cam);
  EXPECT_EQ(server.stats().subscribers, 2);
}

TEST(SimLoad, AFailedAuthenticationIsAnsweredThenTheConnectionCloses) {
  KinematicBackend backend;
  SimServer server(backend, with_credentials());
  server.start();
  RawPeer p(server.url());
  const Message r = p.authenticate("nao", "guess");
  EXPECT_EQ(auth_state_of(r), std::to_string(static_cast<int>(AuthState::Error)));
  EXPECT_TRUE(closed_by_server(p.t, 1s));
  EXPECT_EQ(server.stats().auth_failures, 1u);
}

TEST(SimLoad, RepeatedFailuresFromOneAddressAreSlowedAndTheRightPairStillLogsIn) {
  KinematicBackend backend;
  SimServer server(backend, with_credentials());
  server.start();
  // Five guesses, each on a new connection (the server closes after each): the 2nd..5th wait
  // 50 + 100 + 200 + 400 ms before they are read.
  const auto t0 = Clock::now();
  for (int k = 0; k < 5; ++k) {
    RawPeer p(server.url());
    EXPECT_EQ(auth_state_of(p.authenticate("nao", "guess" + std::to_string(k))),
              std::to_string(static_cast<int>(AuthState::Error)));
  }
  const double guessing = std::chrono::duration<double>(Clock::now() - t0).count();
  EXPECT_GE(guessing, 0.7) << "5 guesses took " << guessing << " s";
  EXPECT_LT(guessing, 3.0);
  // The right pair from the same address waits its turn (800 ms) and is served.
  const auto t1 = Clock::now();
  SessionOptions o;
  o.auth_user = "nao";
  o.auth_token = "secret";
  Session good(server.url(), o);
  EXPECT_EQ(good.services().size(), 4u);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t1).count(), 2.0);
  EXPECT_EQ(server.stats().auth_failures, 5u);
}
