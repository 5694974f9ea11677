#pragma once
// Whether an address is loopback: the simulator serves remote clients only when told to (or with
// credentials), and says whether what it bound can be reached from elsewhere.
#include <sys/socket.h>

#include <string>

namespace anv1::nao::sim {

/// An IPv4 127/8, IPv6 ::1 or IPv4-mapped 127/8 socket address.
bool is_loopback(const sockaddr* address);
/// A listen host that can only be loopback, judged from its text: "localhost" or a loopback address (a
/// name other than localhost may resolve anywhere, so it is not).
bool is_loopback_host(const std::string& host);

}  // namespace anv1::nao::sim
