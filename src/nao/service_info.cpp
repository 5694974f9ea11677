// ServiceInfo, from and to its wire shape (6 or 7 fields).
#include "anv1/nao/service_info.hpp"

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

const Type& service_info_type(bool with_uid) {
  static const Type with = Type::parse(kServiceInfoSignature);
  static const Type without = Type::parse(kServiceInfoSignatureWithoutUid);
  return with_uid ? with : without;
}

ServiceInfo service_info_from_value(const Value& v) {
  if (!v.is_sequence()) throw ProtocolError("ServiceInfo is not a tuple: " + v.type().signature());
  const auto& f = v.items();
  if (f.size() != 6 && f.size() != 7)
    throw ProtocolError("ServiceInfo with " + std::to_string(f.size()) + " fields, expected 6 or 7");
  ServiceInfo s;
  s.name = f[0].to_bytes();
  s.service_id = static_cast<std::uint32_t>(f[1].to_uint());
  s.machine_id = f[2].to_bytes();
  s.process_id = static_cast<std::uint32_t>(f[3].to_uint());
  const auto& endpoints = f[4].items();
  s.endpoints.reserve(endpoints.size());  // bounded: the decoder accepted that many from the bytes
  for (const Value& e : endpoints) s.endpoints.push_back(e.to_bytes());
  s.session_id = f[5].to_bytes();
  if (f.size() == 7) s.object_uid = f[6].to_bytes();
  return s;
}

Value service_info_value(const ServiceInfo& info, bool with_uid) {
  std::vector<Value> f{Value(info.name),       Value(info.service_id),         Value(info.machine_id),
                       Value(info.process_id), Value::strings(info.endpoints), Value(info.session_id)};
  if (with_uid) f.push_back(Value(info.object_uid));
  const Type& t = service_info_type(with_uid);
  return Value::tuple(std::move(f), t.name, t.field_names);
}

std::string encode_service_info(const ServiceInfo& info, bool with_uid) {
  return encode(service_info_value(info, with_uid), service_info_type(with_uid));
}

ServiceInfo decode_service_info(std::string_view bytes, bool with_uid, const DecodeLimits& limits) {
  return service_info_from_value(decode(bytes, service_info_type(with_uid), limits));
}

}  // namespace anv1::nao
