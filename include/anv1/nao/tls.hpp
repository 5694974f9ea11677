#pragma once
/// \file TLS for tcps:// (NAOqi 2.9 / Pepper serves it on port 9503), over OpenSSL on a non-blocking
/// socket. A step never blocks: it says what it waits for (TlsWant), and the caller polls the socket
/// under its own deadline and cancel flag, as for plain TCP. The client verifies the server only when
/// given a CA file (libqi's default is to encrypt without verifying); the server (`anv1 nao sim`)
/// presents a certificate and asks none of its clients.

#include <cstddef>
#include <memory>
#include <string>

struct ssl_st;
struct ssl_ctx_st;

namespace anv1::nao {

/// One side's TLS settings (an OpenSSL SSL_CTX), shared by its connections. TLS 1.2 and later.
class TlsContext {
 public:
  /// A client's: `ca_file` empty encrypts without verifying the peer; otherwise the peer's chain must
  /// verify against the PEM certificates of `ca_file`, and its certificate name the host connected to.
  /// Throws ConfigError (SessionOptions.ca_file) when the file cannot be read or holds no certificate.
  static std::shared_ptr<const TlsContext> client(const std::string& ca_file);
  /// A server's, presenting the PEM certificate (chain) `cert_file` with the private key `key_file`.
  /// Throws ConfigError (SimServerConfig.cert_file / key_file) when one cannot be read or parsed, or
  /// the key is not the certificate's.
  static std::shared_ptr<const TlsContext> server(const std::string& cert_file, const std::string& key_file);
  ~TlsContext();
  TlsContext(const TlsContext&) = delete;
  TlsContext& operator=(const TlsContext&) = delete;

  /// True for a server's context.
  bool is_server() const { return server_; }
  /// The CA file peers are verified against; empty when they are not.
  const std::string& ca_file() const { return ca_file_; }
  /// OpenSSL's handle.
  ssl_ctx_st* native() const { return ctx_; }

 private:
  TlsContext(ssl_ctx_st* ctx, bool server, std::string ca_file);
  ssl_ctx_st* ctx_;
  bool server_;
  std::string ca_file_;
};

/// What a TLS step needs from the socket before it can go on.
enum class TlsWant {
  Nothing,  ///< done (or bytes moved)
  Read,     ///< wait for POLLIN, then call again
  Write     ///< wait for POLLOUT, then call again
};

/// The result of a read or write step: `bytes` moved, or what to wait for, or the peer's end.
struct TlsIo {
  std::size_t bytes = 0;
  TlsWant want = TlsWant::Nothing;
  bool closed = false;  ///< the peer closed the connection (with or without TLS's close_notify)
};

/// The TLS state of one connected non-blocking socket, which it does not own (close it after this).
/// Writes go out with MSG_NOSIGNAL, so that a peer gone never raises SIGPIPE.
class TlsConnection {
 public:
  /// `host`: the name or address the client connected to (SNI, and the certificate's name when the
  /// context verifies); unused by a server. `peer` ("host:port") names the peer in messages.
  TlsConnection(std::shared_ptr<const TlsContext> context, int fd, const std::string& host, std::string peer);
  /// Frees the state; sends nothing (the socket may be closed already: see close_notify).
  ~TlsConnection();
  TlsConnection(const TlsConnection&) = delete;
  TlsConnection& operator=(const TlsConnection&) = delete;

  /// One handshake step: Nothing once it is done. Throws CertificateError when the peer's certificate
  /// fails verification, NetworkError for anything else (the peer closed, or does not speak TLS).
  TlsWant handshake();
  /// True once the handshake is done.
  bool established() const { return established_; }
  /// Decrypts up to `n` bytes into `buf`. Throws NetworkError when the TLS stream is broken.
  TlsIo read(char* buf, std::size_t n);
  /// Encrypts and sends up to `n` bytes (n > 0) of `buf`; after a Write or Read want, call again with
  /// the same bytes. Throws NetworkError when the TLS stream is broken.
  TlsIo write(const char* buf, std::size_t n);
  /// True when decrypted bytes wait inside OpenSSL, which poll() cannot see: read before polling.
  bool pending() const;
  /// Tells the peer the stream ends (TLS's close_notify) if the handshake finished and the socket
  /// takes it at once; call before closing the socket. Never throws, never waits.
  void close_notify() noexcept;

 private:
  // The failure of a step, as one line; `what` is "handshake", "read" or "write".
  [[noreturn]] void fail(const char* what, int ssl_error);
  // What SSL_read_ex's or SSL_write_ex's return `rc`, with `moved` bytes, means; `what` as for fail.
  TlsIo result_of(const char* what, int rc, std::size_t moved);
  std::shared_ptr<const TlsContext> context_;
  ssl_st* ssl_ = nullptr;
  std::string peer_;
  std::string host_;
  bool established_ = false;
};

}  // namespace anv1::nao
