// tcps://: the C++ client against the C++ simulated NAO over TLS (calls, camera, credentials,
// certificate checks), and the faults of the TLS path, one per test: the error type, its one line, and
// a bound on the time it took.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <thread>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/proxies.hpp"
#include "anv1/nao/session.hpp"
#include "anv1/nao_sim/kinematic_backend.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "support/raw_peer.hpp"
#include "support/session_failure.hpp"
#include "support/test_certificates.hpp"

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

const anv1::test::TestCertificates& certs() {
  static const anv1::test::TestCertificates c;
  return c;
}

SimServerConfig tls_config(const std::string& name = "server") {
  SimServerConfig c;
  c.listen = "tcps://127.0.0.1:0";
  c.cert_file = certs().pem(name);
  c.key_file = certs().key(name);
  return c;
}

SessionOptions quick(const std::string& ca_file = "") {
  SessionOptions o;
  o.connect_timeout = 1000ms;
  o.call_timeout = 1000ms;
  o.ca_file = ca_file;
  return o;
}

// A session that fails must fail with a clear line well before the default call timeout (10 s): a
// client that ignored its deadlines, or hung, would not (support/session_failure.hpp).
template <typename E>
std::string connect_error(const std::string& url, const SessionOptions& o, std::chrono::milliseconds at_least = 0ms) {
  return anv1::test::session_failure<E>(url, o, at_least);
}

struct TlsSim : ::testing::Test {
  KinematicBackend backend{0.3};
  std::unique_ptr<SimServer> server;
  void SetUp() override { start(tls_config()); }
  void start(SimServerConfig c) {
    server.reset();
    server = std::make_unique<SimServer>(backend, c);
    server->start();
  }
  std::string url(const std::string& host = "127.0.0.1") const {
    return "tcps://" + host + ":" + std::to_string(server->port());
  }
};

// A peer that speaks no TLS, or stops halfway: tcps:// at a RawPeer.
class RawPeer {
 public:
  explicit RawPeer(std::function<void(int)> behave) : peer_(std::move(behave)) {}
  std::string url() const { return "tcps://127.0.0.1:" + std::to_string(peer_.port()); }

 private:
  anv1::test::RawPeer peer_;
};

// Reads what arrives within `for_at_most` (the ClientHello).
std::string read_some(int fd, std::chrono::milliseconds for_at_most) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(for_at_most.count())) <= 0) return "";
  char buf[4096];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
}

// A raw TCP connection to `port` on 127.0.0.1, for a client that misbehaves towards the server.
int raw_connect(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) throw std::runtime_error("connect");
  return fd;
}

// True when the server closed `fd` (EOF) within `within`.
bool closed_by_server(int fd, std::chrono::milliseconds within) {
  const auto deadline = std::chrono::steady_clock::now() + within;
  char buf[4096];
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 20) <= 0) continue;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return true;
  }
  return false;
}

}  // namespace

// ---- the simulated NAO over TLS --------------------------------------------------------------------

TEST_F(TlsSim, TheServerSaysTcpsAndListsTcpsEndpoints) {
  EXPECT_EQ(server->url(), url());
  Session s(url());
  ServiceInfo m = s.service("ALMotion");
  ASSERT_EQ(m.endpoints.size(), 1u);
  EXPECT_EQ(m.endpoints[0], url());
  EXPECT_EQ(s.server_capabilities().find("__qi_auth_state")->to_int(), 3);
}

TEST_F(TlsSim, AnglesAndCameraFramesGoOverTls) {
  Session s(url());
  Motion motion(s);
  EXPECT_NEAR(motion.get_angle("HeadYaw", true), 0.0, 1e-6);
  motion.set_stiffnesses({"HeadYaw"}, {1.0});
  motion.set_angles({"HeadYaw"}, {0.4}, 1.0);
  EXPECT_NEAR(motion.get_angle("HeadYaw", false), 0.4, 1e-6);
  VideoDevice video(s);
  CameraSettings cam;
  cam.resolution = Resolution::QQVGA;  // 160x120: several TLS records per frame
  CameraSubscription sub(video, cam);
  for (int k = 0; k < 3; ++k) {
    anv1::Image img = sub.frame();
    EXPECT_EQ(img.width, 160);
    EXPECT_EQ(img.height, 120);
  }
  sub.release();
  EXPECT_EQ(server->stats().subscribers, 0);
}

TEST_F(TlsSim, CredentialsWorkOverTls) {
  SimServerConfig c = tls_config();
  c.auth_user = "nao";
  c.auth_token = "s3cret";
  start(c);
  SessionOptions o = quick();
  o.auth_user = "nao";
  o.auth_token = "s3cret";
  Session s(url(), o);
  EXPECT_NO_THROW(Motion(s).get_angle("HeadYaw", true));
  o.auth_token = "wrong";
  EXPECT_NE(connect_error<RemoteError>(url(), o).find("authentication refused"), std::string::npos);
}

TEST_F(TlsSim, WithoutACaFileAnUnverifiedCertificateIsAccepted) {
  start(tls_config("self_signed"));  // as libqi's client does: encrypted, not verified
  Session s(url(), quick());
  EXPECT_NO_THROW(s.services());
}

TEST_F(TlsSim, TheRightCaVerifiesTheServerByAddressAndByName) {
  Session by_ip(url(), quick(certs().pem("ca")));
  EXPECT_NO_THROW(Motion(by_ip).get_angle("HeadYaw", true));
  // localhost may resolve to ::1 first, where nothing listens: the next address is tried.
  Session by_name(url("localhost"), quick(certs().pem("ca")));
  EXPECT_NO_THROW(by_name.services());
}

TEST_F(TlsSim, ACertificateOfAnotherCaIsACertificateError) {
  const std::string what = connect_error<CertificateError>(url(), quick(certs().pem("other_ca")));
  EXPECT_EQ(what, "TLS: the certificate of 127.0.0.1:" + std::to_string(server->port()) +
                      " failed verification: unable to get local issuer certificate (checked against " +
                      certs().pem("other_ca") + ")");
}

TEST_F(TlsSim, ASelfSignedCertificateIsACertificateError) {
  start(tls_config("self_signed"));
  const std::string what = connect_error<CertificateError>(url(), quick(certs().pem("ca")));
  EXPECT_NE(what.find("failed verification: self-signed certificate (checked against " + certs().pem("ca") + ")"),
            std::string::npos)
      << what;
}

TEST_F(TlsSim, ACertificateForAnotherHostIsACertificateError) {
  start(tls_config("other_name"));  // the test CA's, for robot.example only
  EXPECT_NE(connect_error<CertificateError>(url(), quick(certs().pem("ca")))
                .find("failed verification: IP address mismatch (the certificate is not for 127.0.0.1)"),
            std::string::npos);
  EXPECT_NE(connect_error<CertificateError>(url("localhost"), quick(certs().pem("ca")))
                .find("failed verification: hostname mismatch (the certificate is not for localhost)"),
            std::string::npos);
}

TEST_F(TlsSim, ACaFileThatCannotBeReadIsAConfigError) {
  try {
    Session s(url(), quick("/nonexistent/ca.pem"));
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "SessionOptions.ca_file must be a readable PEM file of CA certificates, got '/nonexistent/ca.pem' "
                 "(No such file or directory)");
  }
  const std::string not_pem = (certs().dir() / "not_a_ca.txt").string();
  std::ofstream(not_pem) << "not a certificate\n";
  try {
    Session s(url(), quick(not_pem));
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("SessionOptions.ca_file must be a readable PEM file of CA certificates, got '" +
                                         not_pem + "' ("),
              std::string::npos)
        << e.what();
  }
}

TEST_F(TlsSim, ACaFileWithAPlainUrlIsAConfigError) {
  try {
    Session s("tcp://127.0.0.1:1", quick(certs().pem("ca")));
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_EQ(e.field(), "SessionOptions.ca_file");
    EXPECT_NE(std::string(e.what()).find("certificates are checked over tcps:// only"), std::string::npos) << e.what();
  }
}

TEST(TlsSettings, AServerCertificateOrKeyThatDoesNotServeIsAConfigErrorBeforeListening) {
  KinematicBackend backend;
  const auto error_of = [&](SimServerConfig c) -> std::string {
    try {
      SimServer s(backend, c);
    } catch (const anv1::ConfigError& e) {
      return e.what();
    }
    return "no ConfigError";
  };
  SimServerConfig c = tls_config();
  c.cert_file = "/nonexistent.pem";
  EXPECT_EQ(error_of(c),
            "SimServerConfig.cert_file must be a readable PEM certificate file, got '/nonexistent.pem' (No such file or "
            "directory)");
  c = tls_config();
  c.cert_file = c.key_file;  // a key is not a certificate
  EXPECT_NE(error_of(c).find("SimServerConfig.cert_file must be a readable PEM certificate file, got '"), std::string::npos);
  c = tls_config();
  c.key_file = certs().key("other_name");  // a key, but not this certificate's
  EXPECT_EQ(error_of(c), "SimServerConfig.key_file must be the private key of the certificate in " + certs().pem("server") +
                            ", got '" + certs().key("other_name") + "' (a different key)");
  c = tls_config();
  c.key_file = "";
  EXPECT_EQ(error_of(c), "SimServerConfig.key_file must be a PEM private key file for a tcps:// listen address, got ''");
  c = SimServerConfig{};
  c.listen = "tcp://127.0.0.1:0";
  c.cert_file = certs().pem("server");
  EXPECT_EQ(error_of(c), "SimServerConfig.cert_file must be empty for a tcp:// listen address (TLS is tcps://), got '" +
                             certs().pem("server") + "'");
}

// ---- faults ------------------------------------------------------------------------------------------

TEST(TlsFaults, APlainServerAnsweringATlsClientIsANetworkError) {
  KinematicBackend backend;
  SimServerConfig c;
  c.listen = "tcp://127.0.0.1:0";
  SimServer plain(backend, c);
  plain.start();
  const std::string what =
      connect_error<NetworkError>("tcps://127.0.0.1:" + std::to_string(plain.port()), quick());
  EXPECT_NE(what.find("TLS handshake with 127.0.0.1:" + std::to_string(plain.port()) + " failed"), std::string::npos)
      << what;
  EXPECT_NE(what.find("tcp://"), std::string::npos) << what;  // the hint: it is a plain server
}

TEST_F(TlsSim, APlainClientOfATlsServerIsANetworkErrorSayingSo) {
  const std::string what = connect_error<NetworkError>("tcp://127.0.0.1:" + std::to_string(server->port()), quick());
  EXPECT_NE(what.find("is it a tcps:// server?"), std::string::npos) << what;
  // The server is not harmed: a TLS client is served next.
  Session s(url(), quick());
  EXPECT_NO_THROW(s.services());
}

TEST(TlsFaults, APeerThatNeverAnswersTheHandshakeTimesOutByTheConnectTimeout) {
  RawPeer peer([](int) {});  // accepts, reads nothing, says nothing
  SessionOptions o = quick();
  o.connect_timeout = 300ms;
  const std::string what = connect_error<TimeoutError>(peer.url(), o, 300ms);
  EXPECT_NE(what.find("TLS handshake with 127.0.0.1:"), std::string::npos) << what;
  EXPECT_NE(what.find("timed out after 300 ms"), std::string::npos) << what;
}

TEST(TlsFaults, APeerThatClosesMidHandshakeIsANetworkError) {
  RawPeer peer([](int fd) {
    (void)read_some(fd, 2000ms);  // the ClientHello
    // A handshake record that promises 64 bytes and brings 10, then the end.
    const std::string part = std::string("\x16\x03\x03\x00\x40", 5) + std::string(10, '\x02');
    (void)::send(fd, part.data(), part.size(), MSG_NOSIGNAL);
    ::shutdown(fd, SHUT_RDWR);
  });
  const std::string what = connect_error<NetworkError>(peer.url(), quick());
  EXPECT_NE(what.find("TLS handshake with 127.0.0.1:"), std::string::npos) << what;
  EXPECT_NE(what.find("the peer closed the connection"), std::string::npos) << what;
}

TEST(TlsFaults, GarbageInsteadOfAServerHelloIsANetworkError) {
  RawPeer peer([](int fd) {
    (void)read_some(fd, 2000ms);
    const std::string junk = "HTTP/1.1 400 Bad Request\r\n\r\n";
    (void)::send(fd, junk.data(), junk.size(), MSG_NOSIGNAL);
  });
  const std::string what = connect_error<NetworkError>(peer.url(), quick());
  EXPECT_NE(what.find("the peer does not speak TLS"), std::string::npos) << what;
}

TEST(TlsFaults, TheCancelFlagInterruptsAHandshake) {
  RawPeer peer([](int) {});
  std::atomic<bool> cancel{false};
  SessionOptions o = quick();
  o.connect_timeout = 20000ms;
  o.cancel = &cancel;
  std::thread raise([&] {
    std::this_thread::sleep_for(200ms);
    cancel = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Session s(peer.url(), o);
    ADD_FAILURE() << "no exception";
  } catch (const InterruptedError& e) {
    EXPECT_NE(std::string(e.what()).find("TLS handshake interrupted"), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
  raise.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);  // not the 20 s connect timeout
}

TEST_F(TlsSim, AClientStalledInItsHandshakeStallsNobodyAndIsDroppedByTheReadTimeout) {
  SimServerConfig c = tls_config();
  c.read_timeout = 500ms;
  start(c);
  const int silent = raw_connect(server->port());  // TCP only: never sends its ClientHello
  const int halfway = raw_connect(server->port());
  const std::string hello_part("\x16\x03\x01\x01\x00\x01", 6);  // a ClientHello record's first bytes
  ASSERT_EQ(::send(halfway, hello_part.data(), hello_part.size(), MSG_NOSIGNAL), 6);
  // Meanwhile a TLS client is served at once.
  const auto t0 = std::chrono::steady_clock::now();
  {
    Session s(url(), quick());
    Motion(s).get_angle("HeadYaw", true);
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 400ms);
  // Both stalled ones go by their deadline.
  EXPECT_TRUE(closed_by_server(silent, 3000ms));
  EXPECT_TRUE(closed_by_server(halfway, 3000ms));
  EXPECT_GE(server->stats().dropped, 2u);
  ::close(silent);
  ::close(halfway);
}

TEST_F(TlsSim, AClientThatFailsItsHandshakeIsDroppedAndOthersAreServed) {
  const int junk = raw_connect(server->port());
  const std::string bytes = "GET / HTTP/1.1\r\nHost: nao\r\n\r\n";
  ASSERT_EQ(::send(junk, bytes.data(), bytes.size(), MSG_NOSIGNAL), static_cast<ssize_t>(bytes.size()));
  EXPECT_TRUE(closed_by_server(junk, 2000ms));  // at once, not by the read timeout (5 s)
  ::close(junk);
  Session s(url(), quick());
  EXPECT_NO_THROW(s.services());
}
