#pragma once
/// \file A service's object reached through a Connection, its methods called by name: the ids come
/// from the object's metaObject at run time, never from a convention.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "anv1/nao/connection.hpp"
#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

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

}  // namespace anv1::nao
