// The simulated NAO's ServiceDirectory: every service, at the one endpoint the server listens on.
#include <unistd.h>

#include <stdexcept>

#include "anv1/nao/message.hpp"
#include "anv1/nao/service_info.hpp"
#include "services.hpp"

namespace anv1::nao::sim {

namespace {

constexpr const char* kMachineId = "anv1-sim-nao";

ServiceInfo info_of(const SimObject& o, const std::string& endpoint) {
  ServiceInfo s;
  s.name = o.name;
  s.service_id = o.service_id;
  s.machine_id = kMachineId;
  s.process_id = static_cast<std::uint32_t>(::getpid());
  s.endpoints = {endpoint};
  s.session_id = "anv1-sim-session";
  s.object_uid = std::string(20, static_cast<char>('A' + o.service_id));  // any fixed 20 bytes per service
  return s;
}

}  // namespace

void add_service_directory(ServiceTable& table, std::string endpoint, bool with_uid) {
  SimObject& sd = table.add("ServiceDirectory", kServiceDirectory);
  const std::string sinfo = with_uid ? kServiceInfoSignature : kServiceInfoSignatureWithoutUid;
  const ServiceTable* all = &table;
  sd.add(100, "service", sinfo, "(s)", [all, endpoint, with_uid](const Args& a) {
    const std::string& name = a[0].to_bytes();
    for (const auto& kv : all->services())
      if (kv.second.name == name) return service_info_value(info_of(kv.second, endpoint), with_uid);
    throw std::runtime_error("Cannot find service '" + name + "' in index");  // libqi's wording
  });
  sd.add(101, "services", "[" + sinfo + "]", "()", [all, endpoint, with_uid](const Args&) {
    std::vector<Value> infos;
    for (const auto& kv : all->services()) infos.push_back(service_info_value(info_of(kv.second, endpoint), with_uid));
    return Value::list(service_info_type(with_uid), std::move(infos));
  });
  sd.add(108, "machineId", "s", "()", [](const Args&) { return Value(kMachineId); });
  sd.signals = {{106, "serviceAdded", "(Is)"}, {107, "serviceRemoved", "(Is)"}};
}

}  // namespace anv1::nao::sim
