// metaObject: the method table, from and to its wire shape, and the lookups by name.
#include "anv1/nao/meta_object.hpp"

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

const Type& meta_object_type() {
  static const Type t = Type::parse(kMetaObjectSignature);
  return t;
}

MetaObject meta_object_from_value(const Value& v) {
  MetaObject m;
  if (!v.is_sequence() || v.items().empty()) throw ProtocolError("metaObject reply is not a MetaObject tuple");
  const auto& fields = v.items();
  const auto& methods = fields[0].entries();
  m.methods.reserve(methods.size());  // bounded: the decoder accepted that many entries from the bytes
  for (const auto& kv : methods) {
    const auto& f = kv.second.items();
    if (f.size() < 4) throw ProtocolError("MetaMethod with " + std::to_string(f.size()) + " fields, expected >= 4");
    MetaMethod mm;
    mm.uid = static_cast<std::uint32_t>(f[0].to_uint());
    mm.return_signature = f[1].to_bytes();
    mm.name = f[2].to_bytes();
    mm.parameters_signature = f[3].to_bytes();
    if (f.size() > 4 && f[4].is_bytes()) mm.description = f[4].to_bytes();
    m.methods.push_back(std::move(mm));
  }
  if (fields.size() >= 2) {
    for (const auto& kv : fields[1].entries()) {
      const auto& f = kv.second.items();
      if (f.size() < 3) throw ProtocolError("MetaSignal with " + std::to_string(f.size()) + " fields, expected >= 3");
      m.signals.push_back(MetaSignal{static_cast<std::uint32_t>(f[0].to_uint()), f[1].to_bytes(), f[2].to_bytes()});
    }
  }
  if (fields.size() >= 4 && fields[3].is_bytes()) m.description = fields[3].to_bytes();
  return m;
}

Value meta_object_value(const MetaObject& meta) {
  const Type& t = meta_object_type();
  const Type& method_t = t.children[0].children[1];
  std::vector<std::pair<Value, Value>> ms;
  for (const MetaMethod& mm : meta.methods) {
    Value params = Value::list(method_t.children[5].children[0], {});
    Value f = Value::tuple({Value(mm.uid), Value(mm.return_signature), Value(mm.name), Value(mm.parameters_signature),
                            Value(mm.description), params, Value(std::string())});
    ms.emplace_back(Value(mm.uid), std::move(f));
  }
  Value methods_v = Value::map(Type::of(Kind::UInt32), method_t, std::move(ms));
  std::vector<std::pair<Value, Value>> ss;
  for (const MetaSignal& sg : meta.signals)
    ss.emplace_back(Value(sg.uid), Value::tuple({Value(sg.uid), Value(sg.name), Value(sg.signature)}));
  Value signals_v = Value::map(Type::of(Kind::UInt32), t.children[1].children[1], std::move(ss));
  Value props = Value::map(Type::of(Kind::UInt32), t.children[2].children[1], {});
  return Value::tuple({methods_v, signals_v, props, Value(meta.description)});
}

std::string encode_meta_object(const MetaObject& meta) { return encode(meta_object_value(meta), meta_object_type()); }

MetaObject decode_meta_object(std::string_view body, const DecodeLimits& limits) {
  return meta_object_from_value(decode(body, meta_object_type(), limits));
}

std::vector<const MetaMethod*> MetaObject::overloads(std::string_view name) const {
  std::vector<const MetaMethod*> out;
  for (const MetaMethod& m : methods)
    if (m.name == name) out.push_back(&m);
  return out;
}

namespace {

bool same_signature(std::string_view a, std::string_view b) {
  if (a == b) return true;
  try {
    return Type::parse(a).same_shape(Type::parse(b));
  } catch (const ProtocolError&) {
    return false;
  }
}

}  // namespace

std::string overload_list(const std::vector<const MetaMethod*>& ms) {
  std::string s;
  for (const MetaMethod* m : ms) s += (s.empty() ? "" : ", ") + m->name + "::" + m->parameters_signature;
  return s;
}

const MetaMethod& MetaObject::find(std::string_view name, std::optional<std::string_view> sig) const {
  auto cands = overloads(name);
  if (cands.empty()) throw NotFoundError("no method '" + std::string(name) + "' on this object");
  if (!sig) {
    if (cands.size() == 1) return *cands.front();
    throw NotFoundError("method '" + std::string(name) + "' is overloaded (" + overload_list(cands) +
                        "): give a signature");
  }
  for (const MetaMethod* m : cands)
    if (same_signature(m->parameters_signature, *sig)) return *m;
  throw NotFoundError("no method '" + std::string(name) + "' with parameters " + std::string(*sig) +
                      " (the object has " + overload_list(cands) + ")");
}

}  // namespace anv1::nao
