// The session: the ServiceDirectory's connection, and one more per service endpoint elsewhere.
#include "anv1/nao/session.hpp"

#include <algorithm>
#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

Session::Session(const std::string& url, SessionOptions options) : options_(std::move(options)) {
  options_.validate();
  Url u = parse_url(url);
  directory_ = std::make_shared<Connection>(u, options_);
  directory_object_.emplace(directory_, "ServiceDirectory", kServiceDirectory, kMainObject,
                            directory_->meta_object(kServiceDirectory, kMainObject));
}

Session::~Session() = default;

const CapabilityMap& Session::server_capabilities() const { return directory_->server_capabilities(); }

std::vector<ServiceInfo> Session::services() {
  Value v = directory_object_->call_signature("services", "()", {});
  std::vector<ServiceInfo> out;
  for (const Value& e : v.items()) out.push_back(service_info_from_value(e));
  return out;
}

ServiceInfo Session::service(const std::string& name) {
  Value v;
  try {
    v = directory_object_->call_signature("service", "(s)", {Value(name)});
  } catch (const RemoteError& e) {
    throw NotFoundError("service '" + name + "' not found: " + e.what());
  }
  return service_info_from_value(v);
}

namespace {

bool is_loopback_host(const std::string& h) {
  return h == "localhost" || h.rfind("127.", 0) == 0 || h == "::1";
}

}  // namespace

bool Session::shares_directory_endpoint(const ServiceInfo& info) {
  if (!directory_endpoints_) {
    try {
      directory_endpoints_ = service("ServiceDirectory").endpoints;
    } catch (const NotFoundError&) {
      directory_endpoints_.emplace();  // a directory that does not list itself: nothing shared
    }
  }
  for (const std::string& e : info.endpoints)
    if (std::find(directory_endpoints_->begin(), directory_endpoints_->end(), e) != directory_endpoints_->end()) return true;
  return false;
}

std::shared_ptr<Connection> Session::connection_for(const ServiceInfo& info) {
  // No endpoint at all: the service is reached through the directory's own connection.
  if (info.endpoints.empty()) return directory_;
  const Url& here = directory_->url();
  std::vector<Url> same_host, others;
  for (const std::string& e : info.endpoints) {
    Url u;
    try {
      u = parse_url(e);
    } catch (const std::invalid_argument&) {
      continue;  // qi: relative URIs, unix sockets: not reachable by this client
    }
    // The directory's scheme only: a session asked for over TLS stays encrypted (and verified), and
    // one over tcp:// has no CA file to check a tcps:// endpoint with.
    if (u.tls != here.tls) continue;
    if (u == here) return directory_;
    for (const auto& c : others_)
      if (c->url() == u) return c;
    // A robot lists its own loopback address too; from another machine that would be wrong.
    if (is_loopback_host(u.host) && !is_loopback_host(here.host)) continue;
    (u.host == here.host ? same_host : others).push_back(u);
  }
  // Listed at the ServiceDirectory's own endpoint: the service lives in the directory's process, which
  // the directory's connection reaches whatever lies between (a TLS front before a tcp:// robot, a
  // tunnel), as libqi finds too.
  if (shares_directory_endpoint(info)) return directory_;
  same_host.insert(same_host.end(), others.begin(), others.end());
  std::string errors;
  for (const Url& u : same_host) {
    try {
      auto c = std::make_shared<Connection>(u, options_);
      others_.push_back(c);
      return c;
    } catch (const NetworkError& e) {
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
    } catch (const TimeoutError& e) {
      errors += std::string(errors.empty() ? "" : "; ") + e.what();
    }
  }
  throw NetworkError("cannot reach service '" + info.name + "' at any of its endpoints" +
                     (errors.empty() ? std::string(" (none usable)") : ": " + errors));
}

RemoteObject Session::object(const std::string& name) {
  ServiceInfo info = service(name);
  auto c = connection_for(info);
  MetaObject meta = c->meta_object(info.service_id, kMainObject);
  return RemoteObject(c, info.name, info.service_id, kMainObject, std::move(meta));
}

}  // namespace anv1::nao
