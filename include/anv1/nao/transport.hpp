#pragma once
/// \file Layer 3: a blocking TCP stream built on non-blocking sockets and poll(), so that every
/// connect, TLS handshake, read and write ends by its deadline (no call can hang), plus
/// `tcp://host:port` and `tcps://host:port` (TLS, tls.hpp) URLs.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "anv1/nao/message.hpp"
#include "anv1/nao/tls.hpp"

namespace anv1::nao {

/// A `tcp://host:port` or `tcps://host:port` address.
struct Url {
  std::string host;         ///< name or numeric address (IPv6 without brackets)
  std::uint16_t port = 0;   ///< TCP port
  bool tls = false;         ///< tcps://: TLS over the TCP connection
  /// `tcp://host:port` (or tcps://) again.
  std::string to_string() const;
  /// The same endpoint: host, port and scheme.
  bool operator==(const Url& o) const { return host == o.host && port == o.port && tls == o.tls; }
};

/// Parses `tcp://host:port` or `tcps://host:port` (an IPv6 host in brackets); throws
/// std::invalid_argument naming the accepted forms on anything else.
Url parse_url(std::string_view url);

/// The clock deadlines use.
using Clock = std::chrono::steady_clock;

/// A connected TCP socket, TLS over it for tcps://. Move-only; closes on destruction.
class TcpStream {
 public:
  /// Not connected.
  TcpStream() = default;
  /// Closes the socket.
  ~TcpStream();
  /// Takes over the socket of `o`.
  TcpStream(TcpStream&& o) noexcept;
  /// Closes this socket, takes over that of `o`.
  TcpStream& operator=(TcpStream&& o) noexcept;
  TcpStream(const TcpStream&) = delete;
  TcpStream& operator=(const TcpStream&) = delete;

  /// Connects to host:port (every address the name resolves to, in turn) and, for tcps://, makes the
  /// TLS handshake with `tls` (null: encrypted, not verified), all within `timeout`. Throws
  /// NetworkError (refused, unreachable, unknown host, a failed handshake), CertificateError,
  /// TimeoutError or InterruptedError.
  static TcpStream connect(const Url& url, std::chrono::milliseconds timeout,
                           const std::atomic<bool>* cancel = nullptr,
                           std::shared_ptr<const TlsContext> tls = nullptr);
  /// Takes over a connected socket (made non-blocking here); `peer` names it in messages.
  static TcpStream adopt(int fd, std::string peer);
  /// Makes the TLS handshake as a client of `host` by `deadline`; from then on every byte goes through
  /// TLS. Throws as connect().
  void start_tls(std::shared_ptr<const TlsContext> tls, const std::string& host, Clock::time_point deadline);
  /// True once start_tls() succeeded.
  bool is_tls() const { return tls_ != nullptr; }

  /// Writes all bytes by `deadline`; NetworkError / TimeoutError / InterruptedError.
  void write_all(std::string_view bytes, Clock::time_point deadline);
  /// Reads exactly n bytes into `out` (resized) by `deadline`; NetworkError when the peer closes
  /// first (saying how many bytes of `what` arrived), TimeoutError, InterruptedError.
  void read_exact(std::string& out, std::size_t n, Clock::time_point deadline, const char* what);
  /// Reads one whole message: header first (validated, size bounded by `max_body`), then exactly
  /// the body. A size over the bound fails before any allocation.
  Message read_message(Clock::time_point deadline, std::uint32_t max_body);

  /// True while the socket is open.
  bool is_open() const { return fd_ >= 0; }
  /// Closes the socket, after TLS's close_notify where the socket takes it at once (idempotent).
  void close();
  /// The peer, as "host:port", for messages.
  const std::string& peer() const { return peer_; }
  /// The flag polled (every 50 ms) during waits; raising it aborts them with InterruptedError.
  void set_cancel(const std::atomic<bool>* cancel) { cancel_ = cancel; }

 private:
  explicit TcpStream(int fd, std::string peer) : fd_(fd), peer_(std::move(peer)) {}
  // Waits for `events` on the socket until `deadline`; throws TimeoutError / InterruptedError.
  void wait(short events, Clock::time_point deadline, const char* what);
  int fd_ = -1;
  std::string peer_;
  const std::atomic<bool>* cancel_ = nullptr;
  std::unique_ptr<TlsConnection> tls_;  ///< before fd_ closes, it goes
};

}  // namespace anv1::nao
