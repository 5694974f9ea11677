#pragma once
/// \file An object's method and signal table, as action 2 (metaObject) of every object returns it
/// (docs/naoqi_protocol.md, "metaObject"): plain data and pure functions, no sockets. Method ids
/// differ between NAOqi versions and libqi implementations, so callers look them up here by name.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "anv1/nao/codec.hpp"
#include "anv1/nao/value.hpp"

namespace anv1::nao {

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

/// An object's method table.
struct MetaObject {
  std::vector<MetaMethod> methods;  ///< every method, overloads included
  std::vector<MetaSignal> signals;  ///< every signal
  std::string description;          ///< free text

  /// All methods called `name`.
  std::vector<const MetaMethod*> overloads(std::string_view name) const;
  /// The method called `name` whose parameter signature matches `parameters_signature` (annotations
  /// ignored); when no signature is given, the only overload. NotFoundError otherwise, listing what
  /// the object has.
  const MetaMethod& find(std::string_view name, std::optional<std::string_view> parameters_signature = {}) const;
};

/// "name::(params), ..." for each of `methods`, for error messages.
std::string overload_list(const std::vector<const MetaMethod*>& methods);

/// The signature of the MetaObject structure (what metaObject returns), as libqi declares it.
inline constexpr const char* kMetaObjectSignature =
    "({I(Issss[(ss)<MetaMethodParameter,name,description>]s)<MetaMethod,uid,returnSignature,name,"
    "parametersSignature,description,parameters,returnDescription>}{I(Iss)<MetaSignal,uid,name,"
    "signature>}{I(Iss)<MetaProperty,uid,name,signature>}s)<MetaObject,methods,signals,properties,"
    "description>";

/// kMetaObjectSignature, parsed once.
const Type& meta_object_type();
/// `meta` as a value of meta_object_type(): no properties, no parameter descriptions.
Value meta_object_value(const MetaObject& meta);
/// Reads a decoded MetaObject (from any tuple or list of its shape, e.g. a dynamic reply); methods
/// need at least 4 fields, signals 3, and what a robot adds beyond them is ignored. ProtocolError
/// when the shape is wrong.
MetaObject meta_object_from_value(const Value& v);
/// The bytes of a metaObject reply body.
std::string encode_meta_object(const MetaObject& meta);
/// Decodes a metaObject reply body (bounded by `limits`, as decode); ProtocolError when truncated,
/// malformed or of the wrong shape.
MetaObject decode_meta_object(std::string_view body, const DecodeLimits& limits = {});

}  // namespace anv1::nao
