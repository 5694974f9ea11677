#pragma once
/// \file One exception type per failure kind of the NAOqi client, so that a caller can tell a robot
/// that is unreachable from one that answered with an error or with garbage.

#include <stdexcept>
#include <string>

namespace anv1::nao {

/// Base of every error raised by the NAOqi client and the simulated NAO.
struct NaoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The connection could not be made, was refused, reset or closed by the peer.
struct NetworkError : NaoError {
  using NaoError::NaoError;
};

/// A tcps:// peer's certificate did not verify against the CA file the client was given (its chain,
/// dates or host name); what() names OpenSSL's reason. A NetworkError: the connection was not made.
struct CertificateError : NetworkError {
  using NetworkError::NetworkError;
};

/// A connect, read, write or call did not finish within its time limit.
struct TimeoutError : NaoError {
  using NaoError::NaoError;
};

/// The peer sent bytes that do not follow the qi messaging protocol (wrong magic, a size over the
/// limit, a body that does not decode with its signature), or a value did not fit a signature.
struct ProtocolError : NaoError {
  using NaoError::NaoError;
};

/// The robot answered a call with an Error message; what() carries the robot's own message.
struct RemoteError : NaoError {
  using NaoError::NaoError;
};

/// The name asked for does not exist on the robot: a service, a method, a method signature.
struct NotFoundError : NaoError {
  using NaoError::NaoError;
};

/// The operation was abandoned because the caller's cancel flag was raised (Ctrl-C).
struct InterruptedError : NaoError {
  using NaoError::NaoError;
};

}  // namespace anv1::nao
