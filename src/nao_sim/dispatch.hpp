#pragma once
// One incoming message to its answer: authentication first, then the call routed to a method of a
// service's main object by the header's service and action ids. No sockets.

#include <string>

#include "anv1/nao/message.hpp"
#include "service_table.hpp"

namespace anv1::nao::sim {

/// The credentials clients must send; none required when both are empty.
struct Credentials {
  std::string user;   ///< auth_user
  std::string token;  ///< auth_token
};

/// What one message came to.
struct Dispatched {
  bool answer = false;  ///< `reply` is to be sent (Calls are answered; Posts and stray messages not)
  bool call = false;    ///< the message was a Call
  bool error = false;   ///< `reply` is an Error (also made, though not sent, for a failed Post)
  bool auth_failed = false;  ///< an authenticate call with wrong or missing credentials (the server closes)
  Message reply;        ///< the Reply or Error
};

/// Routes `m` on a connection whose authentication state is `authenticated` (updated by an
/// authenticate call). Never throws for what a client sends: a bad request gets an Error.
Dispatched dispatch(const ServiceTable& services, const Credentials& required, bool& authenticated, const Message& m);

}  // namespace anv1::nao::sim
