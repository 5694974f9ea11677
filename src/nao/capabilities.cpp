// The authenticate capability map, from and to its wire shape.
#include "anv1/nao/capabilities.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

const Value* CapabilityMap::find(std::string_view name) const {
  for (const auto& kv : entries)
    if (kv.first == name) return &kv.second;
  return nullptr;
}

Value capability_map_value(const CapabilityMap& caps) {
  std::vector<std::pair<Value, Value>> es;
  es.reserve(caps.entries.size());
  for (const auto& kv : caps.entries) es.emplace_back(Value(kv.first), Value::dynamic(kv.second));
  return Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic), std::move(es));
}

CapabilityMap capability_map_from_value(const Value& v) {
  const auto& es = v.entries();  // ProtocolError when v is no map
  CapabilityMap caps;
  caps.entries.reserve(es.size());  // bounded: the decoder accepted that many entries from the bytes
  for (const auto& kv : es)
    if (kv.first.is_bytes()) caps.entries.emplace_back(kv.first.to_bytes(), kv.second.unwrap());
  return caps;
}

std::string encode_capability_map(const CapabilityMap& caps) {
  static const Type t = Type::parse(kCapabilityMapSignature);
  return encode(capability_map_value(caps), t);
}

CapabilityMap decode_capability_map(std::string_view body, const DecodeLimits& limits) {
  static const Type t = Type::parse(kCapabilityMapSignature);
  return capability_map_from_value(decode(body, t, limits));
}

}  // namespace anv1::nao
