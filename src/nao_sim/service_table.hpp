#pragma once
// The simulated NAO's objects: each service's main object is a table of methods (metaObject entry,
// parsed signatures, handler), looked up by the action id of a call.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "anv1/nao/meta_object.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao::sim {

/// A call's arguments, decoded with the method's parameter signature.
using Args = std::vector<Value>;
/// A method's body: arguments to result. Throwing answers the call with an Error carrying what().
using Handler = std::function<Value(const Args&)>;

/// One served method.
struct SimMethod {
  MetaMethod meta;  ///< as metaObject lists it
  Type params;      ///< meta.parameters_signature, parsed
  Type ret;         ///< meta.return_signature, parsed
  Handler fn;       ///< the body
};

/// A service's main object.
struct SimObject {
  std::string name;                         ///< the service's name
  std::uint32_t service_id = 0;             ///< the `service` field of calls to it
  std::map<std::uint32_t, SimMethod> methods;  ///< by action id
  std::vector<MetaSignal> signals;          ///< listed by metaObject; never emitted

  /// The method table, in action id order.
  MetaObject meta() const;
  /// Adds (or replaces) method `uid`; the signatures are parsed here (ProtocolError if malformed).
  void add(std::uint32_t uid, const std::string& method_name, const std::string& return_signature,
           const std::string& parameters_signature, Handler fn);
};

/// Every service, by id. Neither copied nor moved: handlers keep a pointer to it.
class ServiceTable {
 public:
  ServiceTable() = default;
  ServiceTable(const ServiceTable&) = delete;
  ServiceTable& operator=(const ServiceTable&) = delete;

  /// Adds service `name` as `id` with the methods every object has, numbered as libqi numbers them
  /// (0 registerEvent, 1 unregisterEvent, 2 metaObject, 7 properties, 8 registerEventWithSignature);
  /// returns its object, for the service's own methods.
  SimObject& add(std::string name, std::uint32_t id);
  /// Service `id`, or nullptr.
  const SimObject* find(std::uint32_t id) const;
  /// Every service, in id order.
  const std::map<std::uint32_t, SimObject>& services() const { return services_; }

 private:
  std::map<std::uint32_t, SimObject> services_;
};

}  // namespace anv1::nao::sim
