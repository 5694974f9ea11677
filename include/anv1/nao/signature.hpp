#pragma once
/// \file qi type signatures: the text that says how a value is laid out on the wire, e.g. `[f]`,
/// `{sm}`, `(sIsI[s]ss)<ServiceInfo,name,...>` (grammar: docs/naoqi_protocol.md, "Signatures").
/// Layer 1 of the NAOqi client, below values and the codec; knows nothing of sockets.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace anv1::nao {

/// A parsed type signature.
struct Type {
  /// The signature character of each kind.
  enum class Kind : char {
    Void = 'v', Bool = 'b', Int8 = 'c', UInt8 = 'C', Int16 = 'w', UInt16 = 'W', Int32 = 'i',
    UInt32 = 'I', Int64 = 'l', UInt64 = 'L', Float = 'f', Double = 'd', String = 's', Raw = 'r',
    Dynamic = 'm', Object = 'o', Unknown = 'X', List = '[', Map = '{', Tuple = '(', Optional = '+'
  };
  Kind kind = Kind::Void;                ///< what this type is
  std::vector<Type> children;            ///< List: element; Map: key, value; Tuple: fields; Optional: inner
  std::string name;                      ///< a tuple's annotation name (`<Name,...>`), may be empty
  std::vector<std::string> field_names;  ///< a tuple's annotated field names, may be empty

  /// Parses one complete signature; throws ProtocolError on a malformed or too deeply nested one.
  static Type parse(std::string_view signature);
  /// The signature text, annotations included.
  std::string signature() const;
  /// True for the integer kinds (c C w W i I l L); b is not one.
  bool is_integer() const;
  /// True for f and d.
  bool is_float() const;

  /// A scalar type of `kind` (no children); std::invalid_argument for a container kind.
  static Type of(Kind kind);
  /// `[element]`.
  static Type list(Type element);
  /// `{key value}`.
  static Type map(Type key, Type value);
  /// `(fields...)`, optionally annotated `<name,field_names...>`.
  static Type tuple(std::vector<Type> fields, std::string name = {}, std::vector<std::string> field_names = {});
  /// `+inner`.
  static Type optional(Type inner);

  /// Structural equality, annotations ignored (they belong only to the signature text).
  bool same_shape(const Type& other) const;
};

/// The values an integer kind holds: [min, max].
struct IntegerRange {
  std::int64_t min;   ///< smallest value (0 for the unsigned kinds)
  std::uint64_t max;  ///< largest value
};

/// True for the signed integer kinds (c w i l).
bool is_signed_integer(Type::Kind kind);
/// The range of an integer kind; std::logic_error for any other kind.
IntegerRange integer_range(Type::Kind kind);

}  // namespace anv1::nao
