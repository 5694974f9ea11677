// Calls by method name: overload choice by parameter signature, then one Connection::call.
#include "anv1/nao/remote_object.hpp"

#include "anv1/nao/codec.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/reply.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

RemoteObject::RemoteObject(std::shared_ptr<Connection> c, std::string name, std::uint32_t sid, std::uint32_t oid,
                           MetaObject meta)
    : connection_(std::move(c)), service_name_(std::move(name)), service_id_(sid), object_id_(oid),
      meta_(std::move(meta)) {}

Value RemoteObject::invoke(const MetaMethod& m, const std::string& body, bool cancellable) {
  Message r = connection_->call(service_id_, object_id_, m.uid, body, service_name_ + "." + m.name, cancellable);
  return decode_reply(r, Type::parse(m.return_signature));
}

Value RemoteObject::call(std::string_view method, const std::vector<Value>& args, bool cancellable) {
  auto cands = meta_.overloads(method);
  if (cands.empty()) throw NotFoundError("service '" + service_name_ + "' has no method '" + std::string(method) + "'");
  Value tuple = Value::tuple(args);
  std::string last_error;
  for (const MetaMethod* m : cands) {
    Type params;
    try {
      params = Type::parse(m->parameters_signature);
    } catch (const ProtocolError& e) {
      last_error = e.what();
      continue;
    }
    if (params.kind != Kind::Tuple || params.children.size() != args.size()) continue;
    std::string body;
    try {
      body = encode(tuple, params);
    } catch (const ProtocolError& e) {
      last_error = e.what();
      continue;
    }
    return invoke(*m, body, cancellable);
  }
  throw NotFoundError("no overload of " + service_name_ + "." + std::string(method) + " takes these " +
                      std::to_string(args.size()) + " arguments (it has " + overload_list(cands) + ")" +
                      (last_error.empty() ? std::string() : ": " + last_error));
}

Value RemoteObject::call_signature(std::string_view method, std::string_view sig, const std::vector<Value>& args,
                                   bool cancellable) {
  const MetaMethod& m = meta_.find(method, sig);
  return invoke(m, encode(Value::tuple(args), Type::parse(m.parameters_signature)), cancellable);
}

}  // namespace anv1::nao
