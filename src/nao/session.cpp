// qi messaging session: authentication, service directory, metaObject, calls.
#include "anv1/nao/session.hpp"

#include <algorithm>
#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

void SessionOptions::validate() const {
  using std::chrono::milliseconds;
  if (connect_timeout < milliseconds(1) || connect_timeout > milliseconds(600000))
    throw std::invalid_argument("SessionOptions.connect_timeout must be in 1 ms .. 600000 ms, got " +
                                std::to_string(connect_timeout.count()) + " ms");
  if (call_timeout < milliseconds(1) || call_timeout > milliseconds(600000))
    throw std::invalid_argument("SessionOptions.call_timeout must be in 1 ms .. 600000 ms, got " +
                                std::to_string(call_timeout.count()) + " ms");
  if (max_message_bytes < 1024u || max_message_bytes > (1u << 30))
    throw std::invalid_argument("SessionOptions.max_message_bytes must be in 1024 .. 1073741824, got " +
                                std::to_string(max_message_bytes));
}

// ---------------------------------------------------------------------------------------------
// MetaObject

const char* MetaObject::signature() {
  return "({I(Issss[(ss)<MetaMethodParameter,name,description>]s)<MetaMethod,uid,returnSignature,name,"
         "parametersSignature,description,parameters,returnDescription>}{I(Iss)<MetaSignal,uid,name,"
         "signature>}{I(Iss)<MetaProperty,uid,name,signature>}s)<MetaObject,methods,signals,properties,"
         "description>";
}

MetaObject MetaObject::from_value(const Value& v) {
  MetaObject m;
  if (!v.is_sequence() || v.items().empty()) throw ProtocolError("metaObject reply is not a MetaObject tuple");
  const auto& fields = v.items();
  for (const auto& kv : fields[0].entries()) {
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

Value MetaObject::to_value() const {
  const Type t = Type::parse(signature());
  const Type& method_t = t.children[0].children[1];
  std::vector<std::pair<Value, Value>> ms;
  for (const MetaMethod& mm : methods) {
    Value params = Value::list(method_t.children[5].children[0], {});
    Value f = Value::tuple({Value(mm.uid), Value(mm.return_signature), Value(mm.name), Value(mm.parameters_signature),
                            Value(mm.description), params, Value(std::string())});
    ms.emplace_back(Value(mm.uid), std::move(f));
  }
  Value methods_v = Value::map(Type::of(Kind::UInt32), method_t, std::move(ms));
  std::vector<std::pair<Value, Value>> ss;
  for (const MetaSignal& sg : signals)
    ss.emplace_back(Value(sg.uid), Value::tuple({Value(sg.uid), Value(sg.name), Value(sg.signature)}));
  Value signals_v = Value::map(Type::of(Kind::UInt32), t.children[1].children[1], std::move(ss));
  Value props = Value::map(Type::of(Kind::UInt32), t.children[2].children[1], {});
  return Value::tuple({methods_v, signals_v, props, Value(description)});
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

std::string list_overloads(const std::vector<const MetaMethod*>& ms) {
  std::string s;
  for (const MetaMethod* m : ms) s += (s.empty() ? "" : ", ") + m->name + "::" + m->parameters_signature;
  return s;
}

}  // namespace

const MetaMethod& MetaObject::find(std::string_view name, std::optional<std::string_view> sig) const {
  auto cands = overloads(name);
  if (cands.empty()) throw NotFoundError("no method '" + std::string(name) + "' on this object");
  if (!sig) {
    if (cands.size() == 1) return *cands.front();
    throw NotFoundError("method '" + std::string(name) + "' is overloaded (" + list_overloads(cands) +
                        "): give a signature");
  }
  for (const MetaMethod* m : cands)
    if (same_signature(m->parameters_signature, *sig)) return *m;
  throw NotFoundError("no method '" + std::string(name) + "' with parameters " + std::string(*sig) +
                      " (the object has " + list_overloads(cands) + ")");
}

// ---------------------------------------------------------------------------------------------
// ServiceInfo

const char* ServiceInfo::signature() {
  return "(sIsI[s]ss)<ServiceInfo,name,serviceId,machineId,processId,endpoints,sessionId,objectUid>";
}
const char* ServiceInfo::signature_without_uid() {
  return "(sIsI[s]s)<ServiceInfo,name,serviceId,machineId,processId,endpoints,sessionId>";
}

ServiceInfo ServiceInfo::from_value(const Value& v) {
  if (!v.is_sequence()) throw ProtocolError("ServiceInfo is not a tuple: " + v.type().signature());
  const auto& f = v.items();
  if (f.size() != 6 && f.size() != 7)
    throw ProtocolError("ServiceInfo with " + std::to_string(f.size()) + " fields, expected 6 or 7");
  ServiceInfo s;
  s.name = f[0].to_bytes();
  s.service_id = static_cast<std::uint32_t>(f[1].to_uint());
  s.machine_id = f[2].to_bytes();
  s.process_id = static_cast<std::uint32_t>(f[3].to_uint());
  for (const Value& e : f[4].items()) s.endpoints.push_back(e.to_bytes());
  s.session_id = f[5].to_bytes();
  if (f.size() == 7) s.object_uid = f[6].to_bytes();
  return s;
}

Value ServiceInfo::to_value(bool with_uid) const {
  std::vector<Value> f{Value(name), Value(service_id), Value(machine_id), Value(process_id), Value::strings(endpoints),
                       Value(session_id)};
  if (with_uid) f.push_back(Value(object_uid));
  Type t = Type::parse(with_uid ? signature() : signature_without_uid());
  Value v = Value::tuple(std::move(f), t.name, t.field_names);
  return v;
}

// ---------------------------------------------------------------------------------------------
// Replies

Value decode_reply(const Message& reply, const Type& ret, const DecodeLimits& limits) {
  if (reply.header.flags & kFlagDynamicPayload) return decode(reply.body, Type::of(Kind::Dynamic), limits);
  if (ret.kind == Kind::Void) return Value();
  return decode(reply.body, ret, limits);
}

std::string error_text(const Message& m) {
  try {
    Value v = decode(m.body, Type::of(Kind::Dynamic));
    if (v.is_bytes()) return v.to_bytes();
    return v.to_text();
  } catch (const ProtocolError&) {
    return "(an error reply of " + std::to_string(m.body.size()) + " bytes that does not decode)";
  }
}

// ---------------------------------------------------------------------------------------------
// Connection

Connection::Connection(const Url& url, const SessionOptions& options) : url_(url), options_(options) {
  options_.validate();
  stream_ = TcpStream::connect(url_, options_.connect_timeout, options_.cancel);
  authenticate();
}

Connection::~Connection() = default;

void Connection::authenticate() {
  // Booleans the peer may rely on. MetaObjectCache and ObjectPtrUID stay off: this client keeps no
  // object cache and takes no object references.
  const Type caps_t = Type::parse("{sm}");
  auto caps_value = [](std::vector<std::pair<std::string, Value>> kv) {
    std::vector<std::pair<Value, Value>> es;
    for (auto& p : kv) es.emplace_back(Value(p.first), Value::dynamic(std::move(p.second)));
    return Value::map(Type::of(Kind::String), Type::of(Kind::Dynamic), std::move(es));
  };
  std::vector<std::pair<std::string, Value>> caps{{"ClientServerSocket", Value(true)},
                                                  {"MessageFlags", Value(true)},
                                                  {"MetaObjectCache", Value(false)},
                                                  {"RemoteCancelableCalls", Value(false)}};
  std::vector<std::pair<std::string, Value>> creds;
  if (!options_.auth_user.empty()) creds.emplace_back("auth_user", Value(options_.auth_user));
  if (!options_.auth_token.empty()) creds.emplace_back("auth_token", Value(options_.auth_token));
  for (const auto& c : creds) caps.push_back(c);
  // A server may ask to continue (state 2); answer with the credentials again, a bounded number of times.
  for (int round = 0; round < 4; ++round) {
    Message reply = call(kServiceServer, 0, kActionAuthenticate, encode(caps_value(caps), caps_t), "authenticate");
    server_caps_ = decode_reply(reply, caps_t);
    const Value* state = server_caps_.entries().empty() ? nullptr : server_caps_.find("__qi_auth_state");
    if (!state) return;  // a server without authentication: nothing more to do
    std::int64_t s = state->to_int();
    if (s == 3) return;
    if (s == 1) {
      const Value* why = server_caps_.find("__qi_auth_err_reason");
      throw RemoteError("authentication refused by " + url_.to_string() +
                        (why && why->is_bytes() ? ": " + why->to_bytes() : std::string()));
    }
    if (s != 2) throw ProtocolError("unknown __qi_auth_state " + std::to_string(s));
    caps = creds;
  }
  throw ProtocolError("authentication with " + url_.to_string() + " did not finish after 4 rounds");
}

Message Connection::call(std::uint32_t service, std::uint32_t object, std::uint32_t action, const std::string& body,
                         const std::string& what, bool cancellable) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!stream_.is_open()) throw NetworkError("connection to " + url_.to_string() + " is closed");
  stream_.set_cancel(cancellable ? options_.cancel : nullptr);
  const auto deadline = Clock::now() + options_.call_timeout;
  MessageHeader h;
  h.id = next_id_++;
  if (next_id_ == 0) next_id_ = 1;
  h.type = MessageType::Call;
  h.service = service;
  h.object = object;
  h.action = action;
  try {
    stream_.write_all(encode_message(h, body), deadline);
    // Skip unrelated traffic (events, capabilities, late replies to calls that timed out), bounded
    // by the deadline and by a count.
    for (int skipped = 0; skipped < 100000; ++skipped) {
      Message r = stream_.read_message(deadline, options_.max_message_bytes);
      if (r.header.id != h.id) continue;
      switch (r.header.type) {
        case MessageType::Reply: return r;
        case MessageType::Error: throw RemoteError(what + ": " + error_text(r));
        case MessageType::Canceled: throw RemoteError(what + ": the call was canceled by the robot");
        default: continue;
      }
    }
    throw ProtocolError(what + ": no reply among 100000 messages");
  } catch (const TimeoutError& e) {
    // The stream may now hold half a message: it cannot be trusted for the next call.
    stream_.close();
    throw TimeoutError(what + ": no reply from " + url_.to_string() + " within " +
                       std::to_string(options_.call_timeout.count()) + " ms (" + e.what() + ")");
  } catch (const NetworkError&) {
    stream_.close();
    throw;
  } catch (const ProtocolError&) {
    stream_.close();  // framing lost
    throw;
  } catch (const InterruptedError&) {
    // Read this call's reply (briefly, ignoring the flag) so the stream stays usable for the calls
    // that release resources on the way out (unsubscribe); close it if the reply does not come.
    stream_.set_cancel(nullptr);
    const auto grace = std::min(deadline, Clock::now() + std::chrono::milliseconds(1000));
    try {
      for (int skipped = 0; skipped < 1000; ++skipped)
        if (stream_.read_message(grace, options_.max_message_bytes).header.id == h.id) break;
    } catch (const NaoError&) {
      stream_.close();
    }
    throw;
  }
}

MetaObject Connection::meta_object(std::uint32_t service, std::uint32_t object) {
  static const Type meta_t = Type::parse(MetaObject::signature());
  Message r = call(service, object, kActionMetaObject, encode(Value(object), Type::of(Kind::UInt32)),
                   "metaObject of service " + std::to_string(service));
  return MetaObject::from_value(decode_reply(r, meta_t));
}

// ---------------------------------------------------------------------------------------------
// RemoteObject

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
                      std::to_string(args.size()) + " arguments (it has " + list_overloads(cands) + ")" +
                      (last_error.empty() ? std::string() : ": " + last_error));
}

Value RemoteObject::call_signature(std::string_view method, std::string_view sig, const std::vector<Value>& args,
                                   bool cancellable) {
  const MetaMethod& m = meta_.find(method, sig);
  return invoke(m, encode(Value::tuple(args), Type::parse(m.parameters_signature)), cancellable);
}

// ---------------------------------------------------------------------------------------------
// Session

Session::Session(const std::string& url, SessionOptions options) : options_(std::move(options)) {
  options_.validate();
  Url u = parse_url(url);
  directory_ = std::make_shared<Connection>(u, options_);
  directory_object_.emplace(directory_, "ServiceDirectory", kServiceDirectory, kMainObject,
                            directory_->meta_object(kServiceDirectory, kMainObject));
}

Session::~Session() = default;

const Value& Session::server_capabilities() const { return directory_->server_capabilities(); }

std::vector<ServiceInfo> Session::services() {
  Value v = directory_object_->call_signature("services", "()", {});
  std::vector<ServiceInfo> out;
  for (const Value& e : v.items()) out.push_back(ServiceInfo::from_value(e));
  return out;
}

ServiceInfo Session::service(const std::string& name) {
  Value v;
  try {
    v = directory_object_->call_signature("service", "(s)", {Value(name)});
  } catch (const RemoteError& e) {
    throw NotFoundError("service '" + name + "' not found: " + e.what());
  }
  return ServiceInfo::from_value(v);
}

namespace {

bool is_loopback_host(const std::string& h) {
  return h == "localhost" || h.rfind("127.", 0) == 0 || h == "::1";
}

}  // namespace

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
      continue;  // tcps://, qi: relative URIs, unix sockets: not reachable by this client
    }
    if (u.host == here.host && u.port == here.port) return directory_;
    for (const auto& c : others_)
      if (c->url().host == u.host && c->url().port == u.port) return c;
    // A robot lists its own loopback address too; from another machine that would be wrong.
    if (is_loopback_host(u.host) && !is_loopback_host(here.host)) continue;
    (u.host == here.host ? same_host : others).push_back(u);
  }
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
