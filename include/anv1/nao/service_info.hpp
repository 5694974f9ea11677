#pragma once
/// \file One service as the ServiceDirectory describes it (`service(s)`, `services()`;
/// docs/naoqi_protocol.md, "ServiceDirectory"): plain data and pure functions, no sockets.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "anv1/nao/codec.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// One service.
struct ServiceInfo {
  std::string name;                    ///< e.g. "ALMotion"
  std::uint32_t service_id = 0;        ///< the `service` field of calls to it
  std::string machine_id;              ///< the robot's id
  std::uint32_t process_id = 0;        ///< the process hosting the service
  std::vector<std::string> endpoints;  ///< URLs, e.g. tcp://127.0.0.1:9559
  std::string session_id;              ///< the hosting session's id
  std::string object_uid;              ///< empty where the robot omits the field (older NAOqi)
};

/// The 7-field signature of current robots and libqi.
inline constexpr const char* kServiceInfoSignature =
    "(sIsI[s]ss)<ServiceInfo,name,serviceId,machineId,processId,endpoints,sessionId,objectUid>";
/// The 6-field signature of older robots (no objectUid).
inline constexpr const char* kServiceInfoSignatureWithoutUid =
    "(sIsI[s]s)<ServiceInfo,name,serviceId,machineId,processId,endpoints,sessionId>";

/// The 7-field type, or the 6-field one when `with_object_uid` is false; parsed once.
const Type& service_info_type(bool with_object_uid = true);
/// `info` as a tuple value, with or without the trailing objectUid field.
Value service_info_value(const ServiceInfo& info, bool with_object_uid = true);
/// Reads a decoded ServiceInfo of 6 or 7 fields (from any tuple or list of that shape);
/// ProtocolError otherwise.
ServiceInfo service_info_from_value(const Value& v);
/// The bytes of a ServiceInfo, with or without objectUid.
std::string encode_service_info(const ServiceInfo& info, bool with_object_uid = true);
/// Decodes the bytes of a ServiceInfo of the given shape (bounded by `limits`, as decode);
/// ProtocolError when truncated or malformed.
ServiceInfo decode_service_info(std::string_view bytes, bool with_object_uid = true, const DecodeLimits& limits = {});

}  // namespace anv1::nao
