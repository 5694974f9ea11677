// TCP transport: non-blocking sockets + poll(), so every wait has a deadline; TLS (tls.cpp) steps in
// between for tcps://, waiting through the same poll().
#include "anv1/nao/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

std::string Url::to_string() const {
  bool v6 = host.find(':') != std::string::npos;
  return (tls ? "tcps://" : "tcp://") + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Url parse_url(std::string_view s) {
  const std::string form = "expected a URL of the form tcp://host:port or tcps://host:port, got '" + std::string(s) + "'";
  constexpr std::string_view plain = "tcp://", tls = "tcps://";
  Url u;
  std::string_view rest;
  if (s.substr(0, plain.size()) == plain) {
    rest = s.substr(plain.size());
  } else if (s.substr(0, tls.size()) == tls) {
    rest = s.substr(tls.size());
    u.tls = true;
  } else {
    throw std::invalid_argument(form);
  }
  if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
  std::string_view port;
  if (!rest.empty() && rest.front() == '[') {
    std::size_t close = rest.find(']');
    if (close == std::string_view::npos || close + 1 >= rest.size() || rest[close + 1] != ':')
      throw std::invalid_argument(form);
    u.host = std::string(rest.substr(1, close - 1));
    port = rest.substr(close + 2);
  } else {
    std::size_t colon = rest.rfind(':');
    if (colon == std::string_view::npos) throw std::invalid_argument(form);
    u.host = std::string(rest.substr(0, colon));
    port = rest.substr(colon + 1);
  }
  if (u.host.empty() || port.empty() || port.size() > 5 ||
      !std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; }))
    throw std::invalid_argument(form);
  unsigned long p = std::stoul(std::string(port));
  if (p > 65535) throw std::invalid_argument("port must be in 0..65535, got " + std::string(port));
  u.port = static_cast<std::uint16_t>(p);
  return u;
}

namespace {

void set_nonblocking(int fd) {
  int fl = ::fcntl(fd, F_GETFL, 0);
  if (fl < 0 || ::fcntl(fd, F_SETFL, fl | O_NONBLOCK) < 0)
    throw NetworkError(std::string("cannot make socket non-blocking: ") + std::strerror(errno));
}

// A TLS record's start (an alert or a handshake, version 3.x): what a tcps:// server answers a plain
// qi message with before it closes.
bool looks_like_tls(const std::string& bytes, std::size_t n) {
  return n >= 3 && (bytes[0] == 0x15 || bytes[0] == 0x16) && bytes[1] == 0x03;
}
constexpr const char* tls_hint = " (it answered with TLS: is it a tcps:// server?)";

int ms_until(Clock::time_point deadline) {
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 50));  // 50 ms slices to notice cancel
}

}  // namespace

TcpStream::~TcpStream() { close(); }
TcpStream::TcpStream(TcpStream&& o) noexcept
    : fd_(o.fd_), peer_(std::move(o.peer_)), cancel_(o.cancel_), tls_(std::move(o.tls_)) {
  o.fd_ = -1;
}
TcpStream& TcpStream::operator=(TcpStream&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = o.fd_;
    peer_ = std::move(o.peer_);
    cancel_ = o.cancel_;
    tls_ = std::move(o.tls_);
    o.fd_ = -1;
  }
  return *this;
}

void TcpStream::close() {
  if (tls_) tls_->close_notify();
  tls_.reset();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

TcpStream TcpStream::adopt(int fd, std::string peer) {
  TcpStream s(fd, std::move(peer));
  set_nonblocking(fd);
  return s;
}

void TcpStream::start_tls(std::shared_ptr<const TlsContext> tls, const std::string& host, Clock::time_point deadline) {
  if (fd_ < 0) throw NetworkError("TLS handshake on a closed connection to " + peer_);
  auto t = std::make_unique<TlsConnection>(std::move(tls), fd_, host, peer_);
  for (TlsWant w = t->handshake(); w != TlsWant::Nothing; w = t->handshake())
    wait(w == TlsWant::Write ? POLLOUT : POLLIN, deadline, "TLS handshake");
  tls_ = std::move(t);
}

TcpStream TcpStream::connect(const Url& url, std::chrono::milliseconds timeout, const std::atomic<bool>* cancel,
                             std::shared_ptr<const TlsContext> tls) {
  const auto deadline = Clock::now() + timeout;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string where = url.host + ":" + std::to_string(url.port);
  int rc = ::getaddrinfo(url.host.c_str(), std::to_string(url.port).c_str(), &hints, &res);
  if (rc != 0) throw NetworkError("cannot resolve '" + url.host + "': " + ::gai_strerror(rc));
  std::string last_error = "no address";
  bool timed_out = false;
  for (addrinfo* ai = res; ai; ai = ai->ai_next) {
    int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_CLOEXEC, ai->ai_protocol);
    if (fd < 0) {
      last_error = std::strerror(errno);
      continue;
    }
    TcpStream s(fd, where);
    s.cancel_ = cancel;
    set_nonblocking(fd);
    if (::connect(fd, ai->ai_addr, ai->ai_addrlen) != 0) {
      if (errno != EINPROGRESS) {
        last_error = std::strerror(errno);
        continue;
      }
      try {
        s.wait(POLLOUT, deadline, "connect");
      } catch (const TimeoutError&) {
        timed_out = true;
        last_error = "timed out";
        break;
      } catch (...) {
        ::freeaddrinfo(res);
        throw;
      }
      int err = 0;
      socklen_t len = sizeof err;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
      if (err != 0) {
        last_error = std::strerror(err);
        continue;
      }
    }
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ::freeaddrinfo(res);
    if (url.tls) {
      try {
        s.start_tls(tls ? std::move(tls) : TlsContext::client(""), url.host, deadline);
      } catch (const TimeoutError&) {
        // A TCP server that is not a TLS one waits for a qi message: say which wait it was.
        throw TimeoutError("TLS handshake with " + where + " timed out after " + std::to_string(timeout.count()) +
                           " ms (does it serve tcps:// there?)");
      }
    }
    return s;
  }
  ::freeaddrinfo(res);
  if (timed_out)
    throw TimeoutError("connect to " + where + " timed out after " + std::to_string(timeout.count()) + " ms");
  throw NetworkError("cannot connect to " + where + ": " + last_error);
}

void TcpStream::wait(short events, Clock::time_point deadline, const char* what) {
  while (true) {
    if (cancel_ && cancel_->load()) throw InterruptedError(std::string(what) + " interrupted");
    pollfd p{fd_, events, 0};
    int rc = ::poll(&p, 1, ms_until(deadline));
    if (rc < 0) {
      if (errno == EINTR) continue;
      throw NetworkError(std::string("poll failed: ") + std::strerror(errno));
    }
    if (rc > 0) return;  // ready, or an error/hang-up the next read/write reports
    if (Clock::now() >= deadline) throw TimeoutError(std::string(what) + " from " + peer_ + " timed out");
  }
}

void TcpStream::write_all(std::string_view bytes, Clock::time_point deadline) {
  if (fd_ < 0) throw NetworkError("write on a closed connection to " + peer_);
  std::size_t done = 0;
  while (done < bytes.size()) {
    if (tls_) {
      const TlsIo io = tls_->write(bytes.data() + done, bytes.size() - done);
      done += io.bytes;
      if (io.closed) throw NetworkError("write to " + peer_ + " failed: the peer closed the connection");
      if (io.want != TlsWant::Nothing) wait(io.want == TlsWant::Write ? POLLOUT : POLLIN, deadline, "write");
      continue;
    }
    ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      wait(POLLOUT, deadline, "write");
      continue;
    }
    throw NetworkError("write to " + peer_ + " failed: " + std::strerror(errno));
  }
}

void TcpStream::read_exact(std::string& out, std::size_t n, Clock::time_point deadline, const char* what) {
  if (fd_ < 0) throw NetworkError("read on a closed connection to " + peer_);
  out.resize(n);
  std::size_t done = 0;
  const auto closed = [&] {
    return NetworkError("connection closed by " + peer_ + " after " + std::to_string(done) + " of " + std::to_string(n) +
                        " bytes of a " + what + (!tls_ && looks_like_tls(out, done) ? tls_hint : ""));
  };
  while (done < n) {
    if (tls_) {
      const TlsIo io = tls_->read(out.data() + done, n - done);
      done += io.bytes;
      if (io.closed) throw closed();
      if (io.want != TlsWant::Nothing) wait(io.want == TlsWant::Write ? POLLOUT : POLLIN, deadline, what);
      continue;
    }
    ssize_t r = ::recv(fd_, out.data() + done, n - done, 0);
    if (r > 0) {
      done += static_cast<std::size_t>(r);
      continue;
    }
    if (r == 0) throw closed();
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      wait(POLLIN, deadline, what);
      continue;
    }
    throw NetworkError("read from " + peer_ + " failed: " + std::strerror(errno));
  }
}

Message TcpStream::read_message(Clock::time_point deadline, std::uint32_t max_body) {
  std::string head;
  read_exact(head, kHeaderSize, deadline, "message header");
  Message m;
  m.header = parse_header(head, max_body);  // bounded before the body is allocated
  read_exact(m.body, m.header.size, deadline, "message body");
  return m;
}

}  // namespace anv1::nao
