// The TLS transport's fuzz entry point (see fuzz_tls_entry.hpp).
#include "fuzz_tls_entry.hpp"

#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include "anv1/nao/errors.hpp"
#include "anv1/nao/tls.hpp"
#include "anv1/nao/transport.hpp"
#include "support/test_certificates.hpp"

namespace anv1::nao {

namespace {

// The server side of mode 1: a handshake, `body` in records of `record` bytes, then close_notify.
void serve(int fd, const std::string& body, std::size_t record) {
  static const test::TestCertificates certs;
  static const auto context = TlsContext::server(certs.pem("server"), certs.key("server"));
  const auto deadline = Clock::now() + std::chrono::seconds(2);
  const auto wait_for = [&](TlsWant w) {
    pollfd p{fd, static_cast<short>(w == TlsWant::Write ? POLLOUT : POLLIN), 0};
    ::poll(&p, 1, 50);
    return Clock::now() < deadline;
  };
  try {
    TlsConnection t(context, fd, "", "fuzz client");
    for (TlsWant w = t.handshake(); w != TlsWant::Nothing; w = t.handshake())
      if (!wait_for(w)) return;
    for (std::size_t off = 0; off < body.size();) {
      const TlsIo io = t.write(body.data() + off, std::min(record, body.size() - off));
      off += io.bytes;
      if (io.closed || (io.want != TlsWant::Nothing && !wait_for(io.want))) return;
    }
    t.close_notify();
  } catch (const NetworkError&) {
  }
}

}  // namespace

int fuzz_tls_client(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const auto client = TlsContext::client("");  // libqi's default: encrypted, not verified
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) throw std::runtime_error("socketpair");
  const bool real_server = (data[0] & 1) != 0;
  std::thread server;
  if (real_server) {
    const std::string body = size > 2 ? std::string(reinterpret_cast<const char*>(data) + 2, size - 2) : std::string();
    const std::size_t record = 1 + (size > 1 ? data[1] : 0);
    server = std::thread([fd = sv[1], body, record] {
      serve(fd, body, record);
      ::shutdown(fd, SHUT_WR);
    });
  } else {
    // All the server says, then its end: the socket buffer (over 100 KB) takes any input at once.
    std::size_t off = 1;
    while (off < size) {
      const ssize_t n = ::send(sv[1], data + off, size - off, MSG_NOSIGNAL);
      if (n <= 0) break;
      off += static_cast<std::size_t>(n);
    }
    ::shutdown(sv[1], SHUT_WR);
  }
  {
    TcpStream s = TcpStream::adopt(sv[0], "fuzz peer");
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    try {
      s.start_tls(client, "127.0.0.1", deadline);
      for (int k = 0; k < 1000; ++k) (void)s.read_message(deadline, 1u << 16);
    } catch (const NetworkError&) {
    } catch (const ProtocolError&) {
    }
  }  // closed here, so that a server still writing sees the end at once
  if (server.joinable()) server.join();
  ::close(sv[1]);
  return 0;
}

}  // namespace anv1::nao
