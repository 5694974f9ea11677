#include "loopback.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

namespace anv1::nao::sim {

namespace {

bool is_loopback(const in_addr& v4) { return (ntohl(v4.s_addr) >> 24) == 127; }

bool is_loopback(const in6_addr& v6) {
  if (IN6_IS_ADDR_LOOPBACK(&v6)) return true;
  return IN6_IS_ADDR_V4MAPPED(&v6) && v6.s6_addr[12] == 127;
}

}  // namespace

bool is_loopback(const sockaddr* a) {
  if (a->sa_family == AF_INET) return is_loopback(reinterpret_cast<const sockaddr_in*>(a)->sin_addr);
  if (a->sa_family == AF_INET6) return is_loopback(reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr);
  return false;
}

bool is_loopback_host(const std::string& host) {
  if (host == "localhost") return true;
  in_addr v4{};
  if (::inet_pton(AF_INET, host.c_str(), &v4) == 1) return is_loopback(v4);
  in6_addr v6{};
  return ::inet_pton(AF_INET6, host.c_str(), &v6) == 1 && is_loopback(v6);
}

}  // namespace anv1::nao::sim
