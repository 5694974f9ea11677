#pragma once
/// \file Layer 3: a blocking TCP stream built on non-blocking sockets and poll(), so that every
/// connect, read and write ends by its deadline (no call can hang), plus `tcp://host:port` URLs.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

#include "anv1/nao/message.hpp"

namespace anv1::nao {

/// A `tcp://host:port` address.
struct Url {
  std::string host;         ///< name or numeric address (IPv6 without brackets)
  std::uint16_t port = 0;   ///< TCP port
  /// `tcp://host:port` again.
  std::string to_string() const;
};

/// Parses `tcp://host:port` (an IPv6 host in brackets); throws std::invalid_argument naming the
/// accepted form on anything else (tcps:// is refused: TLS is not supported).
Url parse_url(std::string_view url);

/// The clock deadlines use.
using Clock = std::chrono::steady_clock;

/// A connected TCP socket. Move-only; closes on destruction.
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

  /// Connects to host:port (every address the name resolves to, in turn) within `timeout`.
  /// Throws NetworkError (refused, unreachable, unknown host) or TimeoutError.
  static TcpStream connect(const Url& url, std::chrono::milliseconds timeout,
                           const std::atomic<bool>* cancel = nullptr);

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
  /// Closes the socket (idempotent).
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
};

}  // namespace anv1::nao
