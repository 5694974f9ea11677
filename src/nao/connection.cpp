// One qi messaging connection: authentication, then calls matched to their replies by id.
#include "anv1/nao/connection.hpp"

#include <algorithm>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"
#include "anv1/nao/reply.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

Connection::Connection(const Url& url, const SessionOptions& options) : url_(url), options_(options) {
  options_.validate();
  if (!url_.tls && !options_.ca_file.empty())
    fail_setting("SessionOptions.ca_file", "empty for a tcp:// URL (certificates are checked over tcps:// only)",
                 "'" + options_.ca_file + "' with " + url_.to_string());
  std::shared_ptr<const TlsContext> tls;
  if (url_.tls) tls = TlsContext::client(options_.ca_file);
  stream_ = TcpStream::connect(url_, options_.connect_timeout, options_.cancel, std::move(tls));
  authenticate();
}

Connection::~Connection() = default;

void Connection::authenticate() {
  // Booleans the peer may rely on. MetaObjectCache and ObjectPtrUID stay off: this client keeps no
  // object cache and takes no object references.
  CapabilityMap caps{{{"ClientServerSocket", Value(true)},
                      {"MessageFlags", Value(true)},
                      {"MetaObjectCache", Value(false)},
                      {"RemoteCancelableCalls", Value(false)}}};
  CapabilityMap creds;
  if (!options_.auth_user.empty()) creds.entries.emplace_back(kAuthUserKey, Value(options_.auth_user));
  if (!options_.auth_token.empty()) creds.entries.emplace_back(kAuthTokenKey, Value(options_.auth_token));
  caps.entries.insert(caps.entries.end(), creds.entries.begin(), creds.entries.end());
  static const Type caps_t = Type::parse(kCapabilityMapSignature);
  // A server may ask to continue; answer with the credentials again, a bounded number of times.
  for (int round = 0; round < 4; ++round) {
    Message reply;
    try {
      reply = call(kServiceServer, 0, kActionAuthenticate, encode_capability_map(caps), "authenticate");
    } catch (const NetworkError& e) {
      // A TLS server drops a plain client at its first message, often with a reset that leaves no
      // trace of TLS to recognise: say what the likely cause is.
      const std::string what = e.what();
      if (url_.tls || round > 0 || what.find("tcps://") != std::string::npos) throw;
      throw NetworkError(what + " (before answering authentication: is it a tcps:// server?)");
    }
    server_caps_ = capability_map_from_value(decode_reply(reply, caps_t));
    const Value* state = server_caps_.find(kAuthStateKey);
    if (!state) return;  // a server without authentication: nothing more to do
    const std::int64_t s = state->to_int();
    if (s == static_cast<std::int64_t>(AuthState::Done)) return;
    if (s == static_cast<std::int64_t>(AuthState::Error)) {
      const Value* why = server_caps_.find(kAuthErrorReasonKey);
      throw RemoteError("authentication refused by " + url_.to_string() +
                        (why && why->is_bytes() ? ": " + why->to_bytes() : std::string()));
    }
    if (s != static_cast<std::int64_t>(AuthState::Continue))
      throw ProtocolError("unknown " + std::string(kAuthStateKey) + " " + std::to_string(s));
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
  Message r = call(service, object, kActionMetaObject, encode(Value(object), Type::of(Kind::UInt32)),
                   "metaObject of service " + std::to_string(service));
  return meta_object_from_value(decode_reply(r, meta_object_type()));
}

}  // namespace anv1::nao
