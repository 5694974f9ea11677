#pragma once
/// \file Layer 4 of the NAOqi client, over connection.hpp and remote_object.hpp: a session.
/// Authenticates with the ServiceDirectory's endpoint, resolves services through it (connecting to
/// a service's own endpoint when it lives elsewhere; docs/naoqi_protocol.md, "ServiceDirectory"),
/// and hands out objects whose methods are called by name: ids differ between NAOqi versions and
/// libqi implementations, so none is hard-coded.
///
/// \code
///   anv1::nao::Session s("tcp://127.0.0.1:9559");
///   auto motion = s.object("ALMotion");
///   anv1::nao::Value yaw = motion.call("getAngles", {"HeadYaw", true});  // [f]
/// \endcode

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/connection.hpp"
#include "anv1/nao/remote_object.hpp"
#include "anv1/nao/service_info.hpp"
#include "anv1/nao/session_options.hpp"

namespace anv1::nao {

/// A session with a robot (or any qi messaging server) reached at `tcp://host:port` or, over TLS,
/// `tcps://host:port`; a service elsewhere is reached at an endpoint of the same scheme.
class Session {
 public:
  /// Connects and authenticates with the ServiceDirectory's endpoint; `options` are validated
  /// (ConfigError), `url` parsed (std::invalid_argument).
  explicit Session(const std::string& url, SessionOptions options = {});
  /// Closes every connection.
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Every service the directory lists.
  std::vector<ServiceInfo> services();
  /// One service's description; NotFoundError when the directory does not know it.
  ServiceInfo service(const std::string& name);
  /// The main object of service `name`, connected (to its own endpoint when it lives elsewhere),
  /// with its metaObject read.
  RemoteObject object(const std::string& name);
  /// The directory connection's server capabilities.
  const CapabilityMap& server_capabilities() const;
  /// The options in force.
  const SessionOptions& options() const { return options_; }

 private:
  std::shared_ptr<Connection> connection_for(const ServiceInfo& info);
  // True when `info` lists an endpoint of the ServiceDirectory's own (asked for once).
  bool shares_directory_endpoint(const ServiceInfo& info);
  SessionOptions options_;
  std::shared_ptr<Connection> directory_;
  std::optional<RemoteObject> directory_object_;  ///< the ServiceDirectory, on directory_
  std::vector<std::shared_ptr<Connection>> others_;
  std::optional<std::vector<std::string>> directory_endpoints_;  ///< the ServiceDirectory's, once asked
};

}  // namespace anv1::nao
