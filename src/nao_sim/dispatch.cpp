// The simulated NAO's request handling: authenticate, then route to a method and encode its result.
#include "dispatch.hpp"

#include <exception>
#include <stdexcept>

#include "anv1/nao/capabilities.hpp"
#include "anv1/nao/codec.hpp"
#include "anv1/nao/reply.hpp"

namespace anv1::nao::sim {

namespace {

using Kind = Type::Kind;

// The reply to authenticate: the server's capabilities and the verdict on the credentials.
Message authenticate(const Credentials& required, bool& authenticated, const Message& m) {
  const CapabilityMap given = decode_capability_map(m.body);
  bool ok = true;
  std::string why;
  if (!required.user.empty() || !required.token.empty()) {
    const Value* u = given.find(kAuthUserKey);
    const Value* t = given.find(kAuthTokenKey);
    ok = u && t && u->is_bytes() && t->is_bytes() && u->to_bytes() == required.user && t->to_bytes() == required.token;
    if (!ok) why = "wrong or missing auth_user / auth_token";
  }
  CapabilityMap caps;
  for (const char* k : {"ClientServerSocket", "MessageFlags"}) caps.entries.emplace_back(k, Value(true));
  for (const char* k : {"MetaObjectCache", "ObjectPtrUID", "RelativeEndpointURI", "RemoteCancelableCalls"})
    caps.entries.emplace_back(k, Value(false));
  const AuthState state = ok ? AuthState::Done : AuthState::Error;
  caps.entries.emplace_back(kAuthStateKey, Value(static_cast<std::uint32_t>(state)));
  if (!ok) caps.entries.emplace_back(kAuthErrorReasonKey, Value(why));
  authenticated = ok;
  return reply_to(m, MessageType::Reply, encode_capability_map(caps));
}

// The reply to a call of a service's method; throws what the call deserves as an Error.
Message call_method(const ServiceTable& services, const Message& m) {
  const SimObject* o = services.find(m.header.service);
  if (!o || m.header.object != kMainObject)
    throw std::invalid_argument("No such object: service " + std::to_string(m.header.service) + ", object " +
                                std::to_string(m.header.object));
  auto mt = o->methods.find(m.header.action);
  if (mt == o->methods.end())
    throw std::invalid_argument(o->name + ": no method with id " + std::to_string(m.header.action));
  const SimMethod& meth = mt->second;
  Value args = (m.header.flags & kFlagDynamicPayload) ? decode(m.body, Type::of(Kind::Dynamic))
                                                      : decode(m.body, meth.params);
  const auto& items = args.items();
  if (items.size() != meth.params.children.size())
    throw std::invalid_argument(meth.meta.name + " takes " + std::to_string(meth.params.children.size()) +
                                " arguments, got " + std::to_string(items.size()));
  Value result = meth.fn(items);
  return reply_to(m, MessageType::Reply, meth.ret.kind == Kind::Void ? std::string() : encode(result, meth.ret));
}

}  // namespace

Dispatched dispatch(const ServiceTable& services, const Credentials& required, bool& authenticated, const Message& m) {
  Dispatched d;
  if (m.header.type != MessageType::Call && m.header.type != MessageType::Post) return d;
  d.call = m.header.type == MessageType::Call;
  d.answer = d.call;
  try {
    if (m.header.service == kServiceServer && m.header.action == kActionAuthenticate) {
      d.reply = authenticate(required, authenticated, m);
      d.auth_failed = !authenticated;
    } else if (!authenticated) {
      throw std::runtime_error("Not authenticated: the first call must be authenticate (service 0, action 8)");
    } else {
      d.reply = call_method(services, m);
    }
  } catch (const std::exception& e) {
    d.error = true;
    d.reply = reply_to(m, MessageType::Error, encode_error_text(e.what()));
  }
  return d;
}

}  // namespace anv1::nao::sim
