#pragma once
/// \file Layer 4: a qi messaging session. Authenticates with a capability map, resolves services
/// through the ServiceDirectory (connecting to a service's own endpoint when it lives elsewhere),
/// reads each object's metaObject and calls methods by name, looking their ids up at run time: ids
/// differ between NAOqi versions and libqi implementations, so none is hard-coded.
///
/// \code
///   anv1::nao::Session s("tcp://127.0.0.1:9559");
///   auto motion = s.object("ALMotion");
///   anv1::nao::Value yaw = motion.call("getAngles", {"HeadYaw", true});  // [f]
/// \endcode

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anv1/nao/message.hpp"
#include "anv1/nao/transport.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

/// Client settings. Validated by Session (std::invalid_argument naming the field).
struct SessionOptions {
  std::chrono::milliseconds connect_timeout{5000};  ///< per TCP connect, 1 ms .. 10 min
  std::chrono::milliseconds call_timeout{10000};    ///< per call, request to reply, 1 ms .. 10 min
  std::uint32_t max_message_bytes = kDefaultMaxBody;  ///< largest body accepted, 1 KiB .. 1 GiB
  std::string auth_user;   ///< sent as auth_user when not empty (NAOqi 2.9 / Pepper)
  std::string auth_token;  ///< sent as auth_token when not empty
  const std::atomic<bool>* cancel = nullptr;  ///< raise to abort waits (Ctrl-C); may be null
  /// Throws std::invalid_argument when a field is out of range.
  void validate() const;
};

/// One entry of a method table.
struct MetaMethod {
  std::uint32_t uid = 0;             ///< the action id calls use
  std::string return_signature;      ///< e.g. "[f]"
  std::string name;                  ///< e.g. "getAngles"
  std::string parameters_signature;  ///< a tuple, e.g. "(mmf)"
  std::string description;           ///< free text, often empty
};

/// One entry of a signal table.
struct MetaSignal {
  std::uint32_t uid = 0;   ///< the event id
  std::string name;        ///< e.g. "serviceAdded"
  std::string signature;   ///< of the event's arguments, e.g. "(Is)"
};

/// An object's method table, as returned by metaObject (action 2).
struct MetaObject {
  std::vector<MetaMethod> methods;  ///< every method, overloads included
  std::vector<MetaSignal> signals;  ///< every signal
  std::string description;          ///< free text

  /// The signature of the MetaObject structure itself (what metaObject returns).
  static const char* signature();
  /// Parses a decoded MetaObject; throws ProtocolError when the shape is wrong.
  static MetaObject from_value(const Value& v);
  /// The MetaObject as a value of type signature() (properties empty).
  Value to_value() const;
  /// All methods called `name`.
  std::vector<const MetaMethod*> overloads(std::string_view name) const;
  /// The method called `name` whose parameter signature matches `parameters_signature` (annotations
  /// ignored); when no signature is given, the only overload. NotFoundError otherwise, listing what
  /// the object has.
  const MetaMethod& find(std::string_view name, std::optional<std::string_view> parameters_signature = {}) const;
};

/// One service, as the ServiceDirectory describes it.
struct ServiceInfo {
  std::string name;                    ///< e.g. "ALMotion"
  std::uint32_t service_id = 0;        ///< the `service` field of calls to it
  std::string machine_id;              ///< the robot's id
  std::uint32_t process_id = 0;        ///< the process hosting the service
  std::vector<std::string> endpoints;  ///< URLs, e.g. tcp://127.0.0.1:9559
  std::string session_id;              ///< the hosting session's id
  std::string object_uid;  ///< empty where the robot omits the field (older NAOqi)

  /// The 7-field signature, and the 6-field one older robots send.
  static const char* signature();
  /// The 6-field signature of older robots.
  static const char* signature_without_uid();
  /// Parses a decoded ServiceInfo of 6 or 7 fields; ProtocolError otherwise.
  static ServiceInfo from_value(const Value& v);
  /// As a tuple value, with or without the trailing objectUid field.
  Value to_value(bool with_object_uid = true) const;
};

/// One authenticated TCP connection: a call is a request message and its reply, matched by id.
/// Thread-safe (one call at a time).
class Connection {
 public:
  /// Connects and authenticates; throws NetworkError / TimeoutError / ProtocolError, RemoteError
  /// when the robot refuses the credentials.
  Connection(const Url& url, const SessionOptions& options);
  /// Closes the socket.
  ~Connection();
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Sends a Call and waits for its Reply; an Error reply is raised as RemoteError carrying the
  /// robot's message (prefixed with `what`). `cancellable` = false ignores the cancel flag (used to
  /// release resources while a Ctrl-C unwinds). After a timeout, a network or a protocol error the
  /// connection is closed (its framing can no longer be trusted): later calls raise NetworkError.
  Message call(std::uint32_t service, std::uint32_t object, std::uint32_t action, const std::string& body,
               const std::string& what, bool cancellable = true);
  /// The metaObject of service/object.
  MetaObject meta_object(std::uint32_t service, std::uint32_t object);
  /// The capability map the server answered with (includes __qi_auth_state).
  const Value& server_capabilities() const { return server_caps_; }
  /// Where this connection goes.
  const Url& url() const { return url_; }
  /// The options in force.
  const SessionOptions& options() const { return options_; }

 private:
  void authenticate();
  Url url_;
  SessionOptions options_;
  TcpStream stream_;
  std::mutex mutex_;
  std::uint32_t next_id_ = 1;
  Value server_caps_;
};

/// Decodes a Reply body: as a dynamic when the header says so, else as `return_signature`
/// (a void return ignores the body).
Value decode_reply(const Message& reply, const Type& return_type, const DecodeLimits& limits = {});
/// The text an Error message carries (a dynamic string), or a description when it has none.
std::string error_text(const Message& error);

/// A method-callable object of a service.
class RemoteObject {
 public:
  /// Prefer Session::object().
  RemoteObject(std::shared_ptr<Connection> connection, std::string service_name, std::uint32_t service_id,
               std::uint32_t object_id, MetaObject meta);
  /// Calls `method` with `args`. Among the overloads with as many parameters as `args`, the first
  /// whose parameter signature the arguments can be encoded with is used. Throws NotFoundError,
  /// RemoteError (the robot's message), and the transport's errors.
  Value call(std::string_view method, const std::vector<Value>& args, bool cancellable = true);
  /// Calls the overload with exactly this parameter signature, e.g. "(mmf)".
  Value call_signature(std::string_view method, std::string_view parameters_signature,
                       const std::vector<Value>& args, bool cancellable = true);
  /// The method table.
  const MetaObject& meta() const { return meta_; }
  /// Service name, as asked for.
  const std::string& service_name() const { return service_name_; }
  /// Service id on this robot.
  std::uint32_t service_id() const { return service_id_; }
  /// The connection the calls go through.
  const std::shared_ptr<Connection>& connection() const { return connection_; }

 private:
  Value invoke(const MetaMethod& m, const std::string& body, bool cancellable);
  std::shared_ptr<Connection> connection_;
  std::string service_name_;
  std::uint32_t service_id_;
  std::uint32_t object_id_;
  MetaObject meta_;
};

/// A session with a robot (or any qi messaging server) reached at `tcp://host:port`.
class Session {
 public:
  /// Connects and authenticates with the ServiceDirectory's endpoint; `options` are validated.
  explicit Session(const std::string& url, SessionOptions options = {});
  /// Closes every connection.
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Every service the directory lists.
  std::vector<ServiceInfo> services();
  /// One service's description; NotFoundError when the directory does not know it.
  ServiceInfo service(const std::string& name);
  /// The main object of service `name`, connected (to its own endpoint when it lives elsewhere),
  /// with its metaObject read.
  RemoteObject object(const std::string& name);
  /// The directory connection's server capabilities.
  const Value& server_capabilities() const;
  /// The options in force.
  const SessionOptions& options() const { return options_; }

 private:
  std::shared_ptr<Connection> connection_for(const ServiceInfo& info);
  SessionOptions options_;
  std::shared_ptr<Connection> directory_;
  std::optional<RemoteObject> directory_object_;  ///< the ServiceDirectory, on directory_
  std::vector<std::shared_ptr<Connection>> others_;
};

}  // namespace anv1::nao
