#pragma once
/// \file Layer 4 of the NAOqi client: one authenticated TCP connection, on which a call is a
/// request message and its reply, matched by id (docs/naoqi_protocol.md, "Messages" and
/// "Authentication").

#include <cstdint>
#include <mutex>
#include <string>

#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/message.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/session_options.hpp"
#include "anv1/nao/transport.hpp"

namespace anv1::nao {

/// One authenticated connection. Thread-safe (one call at a time).
class Connection {
 public:
  /// Connects (for tcps://, verifying the server when options.ca_file is set) and authenticates
  /// (`options` validated); throws ConfigError, NetworkError, CertificateError, TimeoutError,
  /// ProtocolError, RemoteError when the robot refuses the credentials.
  Connection(const Url& url, const SessionOptions& options);
  /// Closes the socket.
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Sends a Call and waits for its Reply; an Error reply is raised as RemoteError carrying the
  /// robot's message (prefixed with `what`). `cancellable` = false ignores the cancel flag (used to
  /// release resources while a Ctrl-C unwinds). After a timeout, a network or a protocol error the
  /// connection is closed (its framing can no longer be trusted): later calls raise NetworkError.
  Message call(std::uint32_t service, std::uint32_t object, std::uint32_t action, const std::string& body,
               const std::string& what, bool cancellable = true);
  /// The metaObject of service/object.
  MetaObject meta_object(std::uint32_t service, std::uint32_t object);
  /// The capability map the server answered with (includes __qi_auth_state where it authenticates).
  const CapabilityMap& server_capabilities() const { return server_caps_; }
  /// Where this connection goes.
  const Url& url() const { return url_; }
  /// The options in force.
  const SessionOptions& options() const { return options_; }

 private:
  void authenticate();
  Url url_;
  SessionOptions options_;
  TcpStream stream_;
  std::mutex mutex_;
  std::uint32_t next_id_ = 1;
  CapabilityMap server_caps_;
};

}  // namespace anv1::nao
