// The simulated NAO's method tables and the methods every object has.
#include "service_table.hpp"

namespace anv1::nao::sim {

using Kind = Type::Kind;

MetaObject SimObject::meta() const {
  MetaObject m;
  for (const auto& kv : methods) m.methods.push_back(kv.second.meta);
  m.signals = signals;
  return m;
}

void SimObject::add(std::uint32_t uid, const std::string& method_name, const std::string& ret,
                    const std::string& params, Handler fn) {
  SimMethod m;
  m.meta = MetaMethod{uid, ret, method_name, params, ""};
  m.params = Type::parse(params);
  m.ret = Type::parse(ret);
  m.fn = std::move(fn);
  methods[uid] = std::move(m);
}

SimObject& ServiceTable::add(std::string name, std::uint32_t id) {
  SimObject& o = services_[id];
  o.name = std::move(name);
  o.service_id = id;
  // Events are never emitted, so (un)registering only has to succeed: the link id goes back.
  o.add(0, "registerEvent", "L", "(IIL)", [](const Args& a) { return Value::unsigned_integer(Kind::UInt64, a[2].to_uint()); });
  o.add(1, "unregisterEvent", "v", "(IIL)", [](const Args&) { return Value(); });
  // Read at call time, so that the table lists the methods added after this one.
  o.add(2, "metaObject", kMetaObjectSignature, "(I)", [this, id](const Args&) {
    return meta_object_value(services_.at(id).meta());
  });
  o.add(7, "properties", "[s]", "()", [](const Args&) { return Value::list(Type::of(Kind::String), {}); });
  o.add(8, "registerEventWithSignature", "L", "(IILs)",
        [](const Args& a) { return Value::unsigned_integer(Kind::UInt64, a[2].to_uint()); });
  return o;
}

const SimObject* ServiceTable::find(std::uint32_t id) const {
  auto it = services_.find(id);
  return it == services_.end() ? nullptr : &it->second;
}

}  // namespace anv1::nao::sim
