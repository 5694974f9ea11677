// The C++ client against the C++ simulated NAO (kinematic backend): session, proxies, NaoHead.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <thread>

#include "anv1/core/nao_spec.hpp"
#include "anv1/core/validate.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/nao_head.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/reply.hpp"
#include "anv1/nao/scoped_interrupt.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "support/loopback_sim.hpp"

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

using anv1::test::loopback;

struct SimFixture : ::testing::Test {
  KinematicBackend backend{0.3};
  std::unique_ptr<SimServer> server;
  void SetUp() override { start(loopback()); }
  void start(SimServerConfig c) {
    server.reset();
    server = std::make_unique<SimServer>(backend, c);
    server->start();
  }
  std::vector<std::string> subscribers(Session& s) {
    std::vector<std::string> out;
    for (const auto& v : s.object("ALVideoDevice").call("getSubscribers", {}).items()) out.push_back(v.to_bytes());
    return out;
  }
};

}  // namespace

TEST_F(SimFixture, PortZeroPicksAPortAndTheUrlSaysWhich) {
  EXPECT_GT(server->port(), 0);
  EXPECT_EQ(server->url(), "tcp://127.0.0.1:" + std::to_string(server->port()));
}

TEST_F(SimFixture, SessionAuthenticatesAndListsTheServices) {
  Session s(server->url());
  const Value* state = s.server_capabilities().find("__qi_auth_state");
  ASSERT_NE(state, nullptr);
  EXPECT_EQ(state->to_int(), 3);
  std::vector<std::string> names;
  for (const auto& i : s.services()) names.push_back(i.name);
  EXPECT_EQ(names, (std::vector<std::string>{"ServiceDirectory", "ALMotion", "ALVideoDevice", "ANV1Simulation"}));
  ServiceInfo m = s.service("ALMotion");
  EXPECT_EQ(m.service_id, 2u);
  ASSERT_EQ(m.endpoints.size(), 1u);
  EXPECT_EQ(m.endpoints[0], server->url());
  EXPECT_EQ(m.object_uid.size(), 20u);
}

TEST_F(SimFixture, AnUnknownServiceIsNotFoundWithTheRobotsMessage) {
  Session s(server->url());
  try {
    s.object("ALTextToSpeech");
    FAIL();
  } catch (const NotFoundError& e) {
    EXPECT_NE(std::string(e.what()).find("Cannot find service 'ALTextToSpeech'"), std::string::npos) << e.what();
  }
}

TEST_F(SimFixture, OlderSixFieldServiceInfoIsUnderstood) {
  SimServerConfig c = loopback();
  c.service_info_object_uid = false;
  start(c);
  Session s(server->url());
  ServiceInfo m = s.service("ALMotion");
  EXPECT_EQ(m.name, "ALMotion");
  EXPECT_TRUE(m.object_uid.empty());
  Motion motion(s);
  EXPECT_EQ(motion.get_limits("HeadYaw").size(), 1u);
}

TEST_F(SimFixture, MethodIdsComeFromTheMetaObjectNotFromAConvention) {
  Session s(server->url());
  RemoteObject motion = s.object("ALMotion");
  // The simulator numbers its methods from 180, unlike libqi; the client still finds them.
  EXPECT_EQ(motion.meta().find("getAngles").uid, 180u);
  EXPECT_THROW(motion.call("noSuchMethod", {}), NotFoundError);
  EXPECT_THROW(motion.call_signature("getAngles", "(s)", {Value("HeadYaw")}), NotFoundError);
  EXPECT_NO_THROW(motion.call_signature("getAngles", "(mb)", {Value("HeadYaw"), Value(true)}));
}

TEST_F(SimFixture, MotionMovesTheHeadOnlyWithStiffness) {
  Session s(server->url());
  Motion motion(s);
  motion.set_angles({"HeadYaw"}, {0.5}, 1.0);
  std::this_thread::sleep_for(150ms);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 0.0, 1e-6);  // stiffness 0: no motion
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  motion.set_angles({"HeadYaw"}, {0.5}, 1.0);
  EXPECT_NEAR(motion.get_angle("HeadYaw", false), 0.5, 1e-6);  // the command, at once
  for (int k = 0; k < 100 && std::abs(motion.get_angle("HeadYaw", true) - 0.5) > 1e-4; ++k) std::this_thread::sleep_for(10ms);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 0.5, 1e-4);
  motion.change_angles({"HeadYaw"}, {-0.2}, 1.0);
  EXPECT_NEAR(motion.get_angle("HeadYaw", false), 0.3, 1e-5);
}

TEST_F(SimFixture, TimeScaleMakesTheHeadMoveFaster) {
  SimServerConfig c = loopback();
  c.time_scale = 50.0;
  start(c);
  Session s(server->url());
  Motion motion(s);
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  // At time scale 1 the move cannot end before its real-time duration: ending before it is what
  // shows the scale, however loaded the machine (it would have to run 50 times slower to fail).
  const auto real_time = std::chrono::duration<double>(1.0 / (0.05 * anv1::nao_spec::kHeadYawMaxVelocity));
  const auto t0 = std::chrono::steady_clock::now();  // before the command, so no move could beat it
  motion.set_angles({"HeadYaw"}, {1.0}, 0.05);  // 0.41 rad/s: 2.4 s at real time, ~50 ms here
  while (std::abs(motion.get_angle("HeadYaw", true) - 1.0) > 1e-4 && std::chrono::steady_clock::now() - t0 < real_time)
    std::this_thread::sleep_for(5ms);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 1.0, 1e-4);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, real_time);
}

TEST_F(SimFixture, LimitsComeFromTheBackend) {
  Session s(server->url());
  Motion motion(s);
  auto l = motion.get_limits("HeadYaw");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_NEAR(l[0].min, -2.0857, 1e-5);
  EXPECT_NEAR(l[0].max, 2.0857, 1e-5);
  EXPECT_NEAR(l[0].max_velocity, 8.26818, 1e-4);
  EXPECT_EQ(motion.get_limits("Head").size(), 2u);
}

TEST_F(SimFixture, AnErrorReplyIsARemoteErrorCarryingTheRobotsMessage) {
  Session s(server->url());
  Motion motion(s);
  try {
    motion.get_angles({"LeftKnee"}, true);
    FAIL();
  } catch (const RemoteError& e) {
    EXPECT_NE(std::string(e.what()).find("'LeftKnee' is not a joint"), std::string::npos) << e.what();
  }
  // The session stays usable after an error reply.
  EXPECT_NO_THROW(motion.get_angle("HeadYaw", true));
}

TEST_F(SimFixture, CameraFramesArriveAsRgbFromEveryColourSpace) {
  Session s(server->url());
  VideoDevice video(s);
  anv1::Image ref;
  for (ColorSpace cs : {ColorSpace::RGB, ColorSpace::BGR, ColorSpace::YUV422, ColorSpace::Y}) {
    CameraSettings c;
    c.color_space = cs;
    c.resolution = Resolution::QQVGA;  // 160x120
    CameraSubscription sub(video, c);
    anv1::Image img = sub.frame();
    ASSERT_EQ(img.width, 160);
    ASSERT_EQ(img.height, 120);
    ASSERT_EQ(img.channels, 3);
    if (cs == ColorSpace::RGB) ref = img;
    const std::uint8_t* centre = img.pixel(38, 60);  // the red disc: bearing 0.3 rad, 42 px left of centre
    if (cs != ColorSpace::Y) {
      EXPECT_GT(centre[0], 150) << static_cast<int>(cs);
      EXPECT_LT(centre[2], 80) << static_cast<int>(cs);
    }
    if (cs == ColorSpace::BGR) {
      EXPECT_EQ(img.data, ref.data);  // BGR converts exactly
    }
  }
  EXPECT_TRUE(subscribers(s).empty());
}

TEST_F(SimFixture, ASubscriptionIsReleasedWhenAnExceptionUnwinds) {
  Session s(server->url());
  VideoDevice video(s);
  try {
    CameraSubscription sub(video, CameraSettings{});
    EXPECT_EQ(subscribers(s).size(), 1u);
    throw std::runtime_error("experiment failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(subscribers(s).empty());
  EXPECT_EQ(server->stats().subscribers, 0);
}

TEST_F(SimFixture, CredentialsAreSentAndCheckedWhenTheServerWantsThem) {
  SimServerConfig c = loopback();
  c.auth_user = "nao";
  c.auth_token = "secret";
  start(c);
  try {
    Session bad(server->url());
    FAIL();
  } catch (const RemoteError& e) {
    EXPECT_NE(std::string(e.what()).find("authentication refused"), std::string::npos) << e.what();
  }
  SessionOptions o;
  o.auth_user = "nao";
  o.auth_token = "secret";
  Session good(server->url(), o);
  EXPECT_EQ(good.services().size(), 4u);
}

TEST_F(SimFixture, CallsBeforeAuthenticationAreRefused) {
  TcpStream t = TcpStream::connect(parse_url(server->url()), 1000ms);
  Message m;
  m.header.id = 1;
  m.header.type = MessageType::Call;
  m.header.service = 1;
  m.header.object = 1;
  m.header.action = 101;
  t.write_all(encode_message(m), Clock::now() + 1s);
  Message r = t.read_message(Clock::now() + 2s, 1u << 20);
  EXPECT_EQ(r.header.type, MessageType::Error);
  EXPECT_NE(error_text(r).find("Not authenticated"), std::string::npos);
}

namespace {

// Authenticates a raw stream (an empty capability map) and checks the reply.
void raw_authenticate(TcpStream& t) {
  Message auth;
  auth.header.id = 1;
  auth.header.type = MessageType::Call;
  auth.header.action = kActionAuthenticate;
  auth.body = encode(Value::map(Type::of(Type::Kind::String), Type::of(Type::Kind::Dynamic), {}), Type::parse("{sm}"));
  t.write_all(encode_message(auth), Clock::now() + 1s);
  ASSERT_EQ(t.read_message(Clock::now() + 2s, 1u << 20).header.type, MessageType::Reply);
}

}  // namespace

TEST_F(SimFixture, ACallWithTheDynamicPayloadFlagIsDecodedAsADynamic) {
  TcpStream t = TcpStream::connect(parse_url(server->url()), 1000ms);
  ASSERT_NO_FATAL_FAILURE(raw_authenticate(t));
  Message call;
  call.header.id = 2;
  call.header.type = MessageType::Call;
  call.header.flags = kFlagDynamicPayload;
  call.header.service = 2;
  call.header.object = 1;
  call.header.action = 180;  // the simulator's getAngles
  call.body = encode(Value::tuple({Value("HeadYaw"), Value(true)}), Type::parse("m"));  // "(sb)" + values
  t.write_all(encode_message(call), Clock::now() + 1s);
  Message r = t.read_message(Clock::now() + 2s, 1u << 20);
  ASSERT_EQ(r.header.type, MessageType::Reply) << error_text(r);
  EXPECT_EQ(decode_reply(r, Type::parse("[f]")).items().size(), 1u);
}

TEST_F(SimFixture, AServerDropsAClientThatSendsAGiganticSize) {
  TcpStream t = TcpStream::connect(parse_url(server->url()), 1000ms);
  MessageHeader h;
  h.type = MessageType::Call;
  h.size = 0xFFFFFFF0u;
  t.write_all(encode_header(h), Clock::now() + 1s);
  EXPECT_THROW(t.read_message(Clock::now() + 2s, 1u << 20), NetworkError);  // closed, nothing allocated
  Session s(server->url());  // and the server still serves others
  EXPECT_EQ(s.services().size(), 4u);
}

TEST_F(SimFixture, NaoHeadAppliesTheIncrementAndWaitsForTheMotion) {
  NaoHeadConfig cfg;
  cfg.yaw_increment = 0.1;
  cfg.fraction_max_speed = 0.2;
  cfg.settle_tolerance = 0.005;
  cfg.use_simulation_service = false;  // behave as on a real robot: a person places the object
  std::vector<anv1::StartSide> placed;
  {
    NaoHead head(server->url(), cfg, [&](anv1::StartSide s) { placed.push_back(s); });
    EXPECT_NEAR(head.limits().max, 2.0857, 1e-5);
    head.reset(anv1::StartSide::Right, 1);
    ASSERT_EQ(placed.size(), 1u);
    EXPECT_EQ(placed[0], anv1::StartSide::Right);
    EXPECT_NEAR(head.yaw(), 0.0, 0.005);
    head.apply(anv1::HeadCommand::MoveLeft);
    EXPECT_NEAR(head.yaw(), 0.1, 0.005);  // settled before apply returned
    head.apply(anv1::HeadCommand::MoveLeft);
    head.apply(anv1::HeadCommand::MoveRight);
    EXPECT_NEAR(head.yaw(), 0.1, 0.01);
    head.apply(anv1::HeadCommand::NoMovement);
    EXPECT_NEAR(head.yaw(), 0.1, 0.01);
    anv1::Image img = head.observe();
    EXPECT_EQ(img.width, 320);
    EXPECT_EQ(server->stats().subscribers, 1);
    EXPECT_FALSE(head.simulated());
    EXPECT_FALSE(head.ground_truth().has_value());
  }
  EXPECT_EQ(server->stats().subscribers, 0);  // released by the destructor
}

TEST_F(SimFixture, NaoHeadLetsTheSimulatorSetTheSceneAndReportTheTruth) {
  NaoHeadConfig cfg;
  cfg.fraction_max_speed = 0.5;
  cfg.settle_tolerance = 0.002;
  cfg.yaw_increment = 0.1;
  bool person_called = false;
  NaoHead head(server->url(), cfg, [&](anv1::StartSide) { person_called = true; });
  ASSERT_TRUE(head.simulated());
  head.reset(anv1::StartSide::Left, 30);  // seed 30: no jitter, disc at +0.35 rad
  EXPECT_FALSE(person_called);
  auto g = head.ground_truth();
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->cell, anv1::Cell::Left);
  EXPECT_NEAR(g->bearing, 0.35, 1e-9);
  for (int k = 0; k < 4; ++k) head.apply(anv1::HeadCommand::MoveLeft);  // 4 x 0.1 rad towards it
  g = head.ground_truth();
  EXPECT_EQ(g->cell, anv1::Cell::Center);
  EXPECT_NEAR(g->bearing, -0.05, 0.01);
  head.reset(anv1::StartSide::Right, 30);
  EXPECT_NEAR(head.yaw(), 0.0, 1e-9);
  EXPECT_EQ(head.ground_truth()->cell, anv1::Cell::Right);
}

TEST_F(SimFixture, NaoHeadMovesTheSimulatorsObjectOnItsArc) {
  // What `anv1 track --robot tcp://...` does each step: ANV1Simulation.objectAzimuth/setObjectAzimuth.
  NaoHead head(server->url(), NaoHeadConfig{});
  ASSERT_TRUE(head.simulated());
  head.reset(anv1::StartSide::Center, 30);  // seed 30: no jitter, disc at bearing 0
  EXPECT_NEAR(head.object_azimuth(), 0.0, 1e-12);
  head.set_object_azimuth(0.35);
  EXPECT_NEAR(head.object_azimuth(), 0.35, 1e-12);
  EXPECT_EQ(head.ground_truth()->cell, anv1::Cell::Left);
  EXPECT_NEAR(head.ground_truth()->bearing, 0.35, 1e-12);
}

TEST_F(SimFixture, NaoHeadClampsToTheRobotsLimits) {
  NaoHeadConfig cfg;
  cfg.yaw_increment = 1.0;
  cfg.fraction_max_speed = 1.0;
  cfg.start_yaw = 1.9;
  cfg.use_simulation_service = false;
  NaoHead head(server->url(), cfg);
  head.reset(anv1::StartSide::Left, 0);
  head.apply(anv1::HeadCommand::MoveLeft);
  EXPECT_NEAR(head.yaw(), 2.0857, 0.02);
}


TEST_F(SimFixture, CallsAndErrorRepliesAreCountedAndAFailedPostGetsNoAnswer) {
  {
    Session s(server->url());  // authenticate + the directory's metaObject
    Motion motion(s);          // service("ALMotion") + its metaObject
    EXPECT_THROW(motion.get_angles({"LeftKnee"}, true), RemoteError);
  }
  SimServerStats st = server->stats();
  EXPECT_EQ(st.calls, 5u);
  EXPECT_EQ(st.errors, 1u);
  TcpStream t = TcpStream::connect(parse_url(server->url()), 1000ms);
  raw_authenticate(t);
  Message post;
  post.header.id = 7;
  post.header.type = MessageType::Post;
  post.header.service = 99;  // no such service: an error, but a Post is never answered
  post.header.object = 1;
  Message call = post;
  call.header.id = 8;
  call.header.type = MessageType::Call;
  call.header.service = 1;
  call.header.action = 108;  // the directory's machineId
  t.write_all(encode_message(post) + encode_message(call), Clock::now() + 1s);
  Message r = t.read_message(Clock::now() + 2s, 1u << 20);
  EXPECT_EQ(r.header.id, 8u);  // the first answer is the call's
  EXPECT_EQ(r.header.type, MessageType::Reply) << error_text(r);
  st = server->stats();
  EXPECT_EQ(st.calls, 7u);   // + authenticate + machineId
  EXPECT_EQ(st.errors, 2u);  // + the Post's
}

TEST_F(SimFixture, ABadSubscriptionIsAnErrorNamingTheArgument) {
  Session s(server->url());
  RemoteObject video = s.object("ALVideoDevice");
  try {
    video.call("subscribeCamera", {Value("x"), Value(0), Value(3), Value(11), Value(5)});
    FAIL();
  } catch (const RemoteError& e) {
    EXPECT_NE(std::string(e.what()).find("ALVideoDevice.subscribeCamera.resolution must be 8 (40x30), 7 (80x60), "
                                         "0 (160x120), 1 (320x240) or 2 (640x480), got 3"),
              std::string::npos)
        << e.what();
  }
  VideoDevice proxy(s);
  CameraSettings c;
  c.color_space = static_cast<ColorSpace>(12);
  EXPECT_THROW(proxy.subscribe_camera(c), anv1::ConfigError);  // refused here, before any call
  EXPECT_TRUE(subscribers(s).empty());
}

TEST_F(SimFixture, TheSimulatorsDefaultsAreTheNaoSpec) {
  namespace spec = anv1::nao_spec;
  Session s(server->url());
  Motion motion(s);
  auto head = motion.get_limits("Head");
  ASSERT_EQ(head.size(), 2u);
  EXPECT_FLOAT_EQ(static_cast<float>(head[0].min), static_cast<float>(spec::kHeadYawMin));
  EXPECT_FLOAT_EQ(static_cast<float>(head[0].max), static_cast<float>(spec::kHeadYawMax));
  EXPECT_FLOAT_EQ(static_cast<float>(head[0].max_velocity), static_cast<float>(spec::kHeadYawMaxVelocity));
  EXPECT_FLOAT_EQ(static_cast<float>(head[1].min), static_cast<float>(spec::kHeadPitchMin));
  EXPECT_FLOAT_EQ(static_cast<float>(head[1].max), static_cast<float>(spec::kHeadPitchMax));
  // HeadPitch is clamped to the spec's range.
  motion.set_stiffnesses({"HeadPitch"}, {1.0});
  motion.set_angles({"HeadPitch"}, {2.0}, 1.0);
  EXPECT_FLOAT_EQ(static_cast<float>(motion.get_angle("HeadPitch", true)), static_cast<float>(spec::kHeadPitchMax));
  // The image array's field-of-view angles: half the top camera's, left and top positive.
  RemoteObject video = s.object("ALVideoDevice");
  const std::string handle = video.call("subscribeCamera", {Value("fov"), Value(0), Value(7), Value(11), Value(5)}).to_bytes();
  const Value img = video.call("getImageRemote", {Value(handle)});
  video.call("unsubscribe", {Value(handle)});
  ASSERT_EQ(img.items().size(), 12u);
  const double h = spec::kTopCameraHorizontalFovDeg * M_PI / 360.0, v = spec::kTopCameraVerticalFovDeg * M_PI / 360.0;
  EXPECT_FLOAT_EQ(static_cast<float>(img.items()[8].to_double()), static_cast<float>(h));
  EXPECT_FLOAT_EQ(static_cast<float>(img.items()[9].to_double()), static_cast<float>(v));
  EXPECT_FLOAT_EQ(static_cast<float>(img.items()[10].to_double()), static_cast<float>(-h));
  EXPECT_FLOAT_EQ(static_cast<float>(img.items()[11].to_double()), static_cast<float>(-v));
  // The kinematic backend's own defaults (HeadWorldSim checks the MuJoCo backend's).
  KinematicBackend k;
  EXPECT_EQ(k.yaw_limits(), std::make_pair(spec::kHeadYawMin, spec::kHeadYawMax));
  EXPECT_EQ(k.max_yaw_velocity(), spec::kHeadYawMaxVelocity);
}

TEST_F(SimFixture, TheKinematicCameraSeesThroughTheSpecsFieldOfView) {
  // A disc at bearing b projects to u = 0.5 - tan(b) / (2 tan(hfov / 2)).
  backend.reset_scene(anv1::StartSide::Left, 30);  // bearing 0.35 rad
  const double hfov = anv1::nao_spec::kTopCameraHorizontalFovDeg * M_PI / 180.0;
  EXPECT_NEAR(backend.ground_truth()->u, 0.5 - std::tan(0.35) / (2.0 * std::tan(hfov / 2.0)), 1e-12);
}

TEST(ScopedInterrupt, CtrlCRaisesTheFlagInsteadOfKillingAndTheHandlerIsRestored) {
  {
    ScopedInterrupt ctrl_c;
    EXPECT_FALSE(ctrl_c.raised());
    EXPECT_THROW(ScopedInterrupt(), std::logic_error);  // one at a time
    std::raise(SIGINT);
    EXPECT_TRUE(ctrl_c.raised());
  }
  struct sigaction now {};
  ::sigaction(SIGINT, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}
