// Faults: a tiny raw-socket server on loopback misbehaves in one way per test; the client must end
// with a clear exception of the right kind, quickly, and without leaking (ASan build).
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <functional>
#include <thread>

#include "anv1/core/validate.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/session.hpp"
#include "support/raw_peer.hpp"
#include "support/session_failure.hpp"

using namespace anv1::nao;
using namespace std::chrono_literals;

namespace {

// Reads a client's first message (header and body) within 5 s; false when it does not come whole.
bool read_first_message(int c, MessageHeader& h) {
  std::string head(kHeaderSize, '\0');
  std::size_t got = 0;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (got < kHeaderSize && std::chrono::steady_clock::now() < deadline) {
    pollfd q{c, POLLIN, 0};
    if (::poll(&q, 1, 100) <= 0) continue;
    ssize_t n = ::recv(c, head.data() + got, kHeaderSize - got, 0);
    if (n <= 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != kHeaderSize) return false;
  h = parse_header(head);
  std::string body(h.size, '\0');
  std::size_t b = 0;
  while (b < h.size) {
    ssize_t n = ::recv(c, body.data() + b, h.size - b, 0);
    if (n <= 0) break;
    b += static_cast<std::size_t>(n);
  }
  return true;
}

// Accepts one client on 127.0.0.1, reads its first message, then runs `behave(fd, first_header)` and
// holds the connection (a server that never answers).
class RawServer {
 public:
  explicit RawServer(std::function<void(int, const MessageHeader&)> behave)
      : peer_([behave = std::move(behave)](int c) {
          MessageHeader h;
          if (read_first_message(c, h)) behave(c, h);
        }) {}
  std::string url() const { return "tcp://127.0.0.1:" + std::to_string(peer_.port()); }

 private:
  anv1::test::RawPeer peer_;
};

void send_bytes(int fd, const std::string& b) { ASSERT_EQ(::send(fd, b.data(), b.size(), MSG_NOSIGNAL), static_cast<ssize_t>(b.size())); }

SessionOptions quick() {
  SessionOptions o;
  o.connect_timeout = 1000ms;
  o.call_timeout = 300ms;
  return o;
}

// A session to `url` with quick()'s timeouts that must fail with E (support/session_failure.hpp).
template <typename E>
std::string expect_throws_quickly(const std::string& url, std::chrono::milliseconds at_least = 0ms) {
  return anv1::test::session_failure<E>(url, quick(), at_least);
}

}  // namespace

TEST(Faults, ServerClosingMidReplyIsANetworkError) {
  RawServer srv([](int fd, const MessageHeader& h) {
    MessageHeader r = h;
    r.type = MessageType::Reply;
    r.size = 100;
    send_bytes(fd, encode_header(r) + std::string(10, 'x'));
    ::shutdown(fd, SHUT_RDWR);
  });
  std::string what = expect_throws_quickly<NetworkError>(srv.url());
  EXPECT_NE(what.find("after 10 of 100 bytes"), std::string::npos) << what;
}

TEST(Faults, WrongMagicIsAProtocolError) {
  RawServer srv([](int fd, const MessageHeader&) { send_bytes(fd, "HTTP/1.1 400 Bad Request\r\n\r\n"); });
  std::string what = expect_throws_quickly<ProtocolError>(srv.url());
  EXPECT_NE(what.find("wrong magic"), std::string::npos) << what;
}

TEST(Faults, GiganticSizeFieldIsAProtocolErrorWithoutAllocating) {
  RawServer srv([](int fd, const MessageHeader& h) {
    MessageHeader r = h;
    r.type = MessageType::Reply;
    r.size = 0xFFFFFF00u;  // ~4 GiB announced; nothing follows
    send_bytes(fd, encode_header(r));
  });
  std::string what = expect_throws_quickly<ProtocolError>(srv.url());
  EXPECT_NE(what.find("exceeds the limit"), std::string::npos) << what;
}

TEST(Faults, AReplyThatNeverComesIsATimeout) {
  RawServer srv([](int, const MessageHeader&) {});
  // At least the call timeout, less a margin for the wait's millisecond rounding.
  std::string what = expect_throws_quickly<TimeoutError>(srv.url(), quick().call_timeout - 20ms);
  EXPECT_NE(what.find("no reply"), std::string::npos) << what;
}

TEST(Faults, AnErrorReplyToAuthenticateIsARemoteErrorWithTheServersMessage) {
  RawServer srv([](int fd, const MessageHeader& h) {
    Message r;
    r.header = h;
    r.header.type = MessageType::Error;
    r.body = encode(Value("go away"), Type::parse("m"));
    send_bytes(fd, encode_message(r));
  });
  std::string what = expect_throws_quickly<RemoteError>(srv.url());
  EXPECT_NE(what.find("go away"), std::string::npos) << what;
}

TEST(Faults, ARefusedConnectionIsANetworkError) {
  int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  const int port = ntohs(a.sin_port);
  ::close(fd);  // nobody listens there now
  expect_throws_quickly<NetworkError>("tcp://127.0.0.1:" + std::to_string(port));
}

TEST(Faults, ACancelFlagAbortsAWaitWithInterruptedError) {
  RawServer srv([](int, const MessageHeader&) {});
  std::atomic<bool> cancel{false};
  SessionOptions o = quick();
  o.call_timeout = 10000ms;
  o.cancel = &cancel;
  std::thread raiser([&] {
    std::this_thread::sleep_for(100ms);
    cancel = true;
  });
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_THROW(Session(srv.url(), o), InterruptedError);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, o.call_timeout);  // the cancel ended it, not the timeout
  raiser.join();
}

TEST(Options, OutOfRangeFieldsAreNamed) {
  SessionOptions o;
  o.call_timeout = 0ms;
  try {
    o.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_STREQ(e.what(), "SessionOptions.call_timeout must be in 1..600000 ms, got 0 ms");
    EXPECT_EQ(e.field(), "SessionOptions.call_timeout");
  }
  o = SessionOptions{};
  o.max_message_bytes = 10;
  try {
    o.validate();
    FAIL();
  } catch (const anv1::ConfigError& e) {
    EXPECT_STREQ(e.what(), "SessionOptions.max_message_bytes must be in 1024..1073741824, got 10");
  }
  o = SessionOptions{};
  o.connect_timeout = 600001ms;
  EXPECT_THROW(o.validate(), anv1::ConfigError);
  o = SessionOptions{};
  o.call_timeout = 0ms;
  EXPECT_THROW(Session("tcp://127.0.0.1:1", o), anv1::ConfigError);  // before any connect
  EXPECT_THROW(Session("http://127.0.0.1:1"), std::invalid_argument);
  EXPECT_THROW(parse_url("tcp://127.0.0.1:99999"), std::invalid_argument);
  EXPECT_EQ(parse_url("tcp://[::1]:9559").host, "::1");
}
