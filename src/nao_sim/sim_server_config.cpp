// SimServerConfig's checks: every setting named in its message, before anything listens.
#include <stdexcept>

#include "anv1/core/validate.hpp"
#include "anv1/nao/transport.hpp"
#include "anv1/nao_sim/sim_server.hpp"
#include "loopback.hpp"

namespace anv1::nao {

void SimServerConfig::validate() const {
  Url u;
  try {
    u = parse_url(listen);
  } catch (const std::invalid_argument&) {
    fail_setting("SimServerConfig.listen", "a URL tcp://host:port or tcps://host:port", "'" + listen + "'");
  }
  if (u.tls) {
    require(!cert_file.empty(), "SimServerConfig.cert_file", "a PEM certificate file for a tcps:// listen address", "''");
    require(!key_file.empty(), "SimServerConfig.key_file", "a PEM private key file for a tcps:// listen address", "''");
  } else {
    const bool cert = !cert_file.empty();
    require(!cert && key_file.empty(), cert ? "SimServerConfig.cert_file" : "SimServerConfig.key_file",
            "empty for a tcp:// listen address (TLS is tcps://)", "'" + (cert ? cert_file : key_file) + "'");
  }
  require(allow_remote || (!auth_user.empty() && !auth_token.empty()) || sim::is_loopback_host(u.host),
          "SimServerConfig.listen",
          "a loopback address (127.0.0.1, ::1, localhost) unless remote clients are allowed or credentials required",
          "'" + listen + "'");
  require_in("SimServerConfig.max_clients", max_clients, 1, 1024);
  require_in("SimServerConfig.max_message_bytes", max_message_bytes, std::uint32_t{1024}, std::uint32_t{1} << 30);
  require_ms_in("SimServerConfig.write_timeout", write_timeout, 1, 60000);
  require_ms_in("SimServerConfig.read_timeout", read_timeout, 1, 600000);
  require_ms_in("SimServerConfig.idle_timeout", idle_timeout, 1, 3600000);
  require_in_left_open("SimServerConfig.max_advance", max_advance, 0.0, 10.0);
  require_in_left_open("SimServerConfig.time_scale", time_scale, 0.0, 1000.0);
  require_in("SimServerConfig.max_subscribers", max_subscribers, 1, 64);
}

}  // namespace anv1::nao
