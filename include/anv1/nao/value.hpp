#pragma once
/// \file The qi messaging value codec: type signatures, a value tree, and the binary encoding
/// (REFERENCE.md section 4). Layer 1 of the NAOqi client; knows nothing of sockets.
///
/// Encoding is driven by a target signature: a value is converted to what the peer declared (a
/// double sent where `f` is declared goes out as 4 bytes), and the decoder keeps each value's exact
/// wire type. Readers use the robust accessors (to_double, to_int, to_bytes, items, ...) which look
/// through dynamics and accept any numeric width, because robots and libqi pick widths freely
/// (libqi's Python binding sends Python numbers inside dynamics as `l` and `d`).

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace anv1::nao {

/// A parsed type signature, e.g. `[f]`, `{sm}`, `(sIsI[s]ss)<ServiceInfo,name,...>`.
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
  /// True for the integer kinds (c C w W i I l L) and b is excluded.
  bool is_integer() const;
  /// True for f and d.
  bool is_float() const;

  /// A scalar type of `kind` (no children).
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

/// Limits the decoder enforces, so that hostile bytes cannot make it recurse or allocate unboundedly.
struct DecodeLimits {
  int max_depth = 64;                       ///< nesting of containers and dynamics
  std::size_t max_signature_bytes = 4096;   ///< a dynamic's embedded signature
  std::size_t max_zero_size_elements = 4096;  ///< count of a list of zero-byte elements (e.g. `[()]`)
};

/// A decoded or constructed qi value. Each value knows its exact wire type.
class Value {
 public:
  /// The void value (signature `v`).
  Value() = default;
  Value(bool b);                 ///< `b`
  Value(std::int32_t x);         ///< `i`
  Value(std::uint32_t x);        ///< `I`
  Value(std::int64_t x);         ///< `l`
  Value(std::uint64_t x);        ///< `L`
  Value(float x);                ///< `f`
  Value(double x);               ///< `d`
  Value(const char* s);          ///< `s`
  Value(std::string s);          ///< `s`

  /// An integer of any width kind (c C w W i I l L); throws ProtocolError when out of its range.
  static Value integer(Type::Kind kind, std::int64_t x);
  /// An unsigned integer of any width kind; throws ProtocolError when out of its range.
  static Value unsigned_integer(Type::Kind kind, std::uint64_t x);
  /// Raw bytes (`r`).
  static Value raw(std::string bytes);
  /// A list of `element`; each item is converted to `element` when encoded.
  static Value list(Type element, std::vector<Value> items);
  /// A list of strings (`[s]`).
  static Value strings(const std::vector<std::string>& items);
  /// A list of floats (`[f]`).
  static Value floats(const std::vector<float>& items);
  /// A map.
  static Value map(Type key, Type value, std::vector<std::pair<Value, Value>> entries);
  /// A tuple whose field types are the items' own types.
  static Value tuple(std::vector<Value> fields, std::string name = {}, std::vector<std::string> field_names = {});
  /// A dynamic (`m`) holding `inner`, sent with inner's own signature.
  static Value dynamic(Value inner);
  /// An optional (`+inner`), empty when `v` is nullopt.
  static Value optional(Type inner, std::optional<Value> v);

  /// The exact type (wire signature) of this value.
  const Type& type() const { return type_; }
  /// This value with any dynamic wrappers removed.
  const Value& unwrap() const;

  /// True when the value (through dynamics) is a number of any width, or a bool.
  bool is_number() const;
  /// True when the value (through dynamics) is a string or raw bytes.
  bool is_bytes() const;
  /// True when the value (through dynamics) is a list or a tuple.
  bool is_sequence() const;
  /// True for void (also a dynamic holding void).
  bool is_void() const;
  /// Any number (any width, bool included) as a double; ProtocolError otherwise.
  double to_double() const;
  /// Any integer (any width) or an integral float as int64; ProtocolError otherwise or out of range.
  std::int64_t to_int() const;
  /// Any non-negative integer (any width, uint64 exact) or integral float; ProtocolError otherwise.
  std::uint64_t to_uint() const;
  /// A bool, or a number (non-zero = true).
  bool to_bool() const;
  /// The bytes of a string or raw value; ProtocolError otherwise.
  const std::string& to_bytes() const&;
  /// On a temporary (e.g. `obj.call(...).to_bytes()`), a copy, so that nothing dangles.
  std::string to_bytes() &&;
  /// Elements of a list or fields of a tuple; ProtocolError otherwise.
  const std::vector<Value>& items() const&;
  /// On a temporary (e.g. `for (auto& x : obj.call(...).items())`), a copy, so that nothing dangles.
  std::vector<Value> items() &&;
  /// Entries of a map; ProtocolError otherwise.
  const std::vector<std::pair<Value, Value>>& entries() const&;
  /// On a temporary, a copy.
  std::vector<std::pair<Value, Value>> entries() &&;
  /// The value of a map entry whose key is the string `key`, or nullptr.
  const Value* find(std::string_view key) const;
  /// The optional's content, or nullptr when empty (ProtocolError when not an optional).
  const Value* optional_value() const;
  /// A readable rendering for logs and the probe, e.g. `[0.5, "HeadYaw", <raw 12 bytes>]`.
  std::string to_text() const;

 private:
  friend class Decoder;
  Type type_;
  union {
    bool b;
    std::int64_t i;
    std::uint64_t u;
    double d;
  } scalar_{};
  std::string bytes_;
  std::vector<Value> items_;  // list elements, tuple fields, dynamic content, optional content
  std::vector<std::pair<Value, Value>> entries_;
};

/// Appends `v` encoded as type `t` to `out`, converting numbers, strings and containers to what `t`
/// declares; a value sent as `m` carries its own signature. Throws ProtocolError when `v` does not
/// fit `t` (a string where a number is declared, an integer out of range, a wrong tuple arity).
void encode(const Value& v, const Type& t, std::string& out);
/// `encode` into a new string.
std::string encode(const Value& v, const Type& t);
/// Encodes `v` with its own type.
std::string encode(const Value& v);

/// Decodes one value of type `t` from the front of `bytes`; sets `consumed` to the bytes used.
/// Throws ProtocolError on truncated or malformed input; never allocates more than the input can
/// justify.
Value decode_prefix(std::string_view bytes, const Type& t, std::size_t& consumed, const DecodeLimits& limits = {});
/// Decodes exactly one value of type `t` filling all of `bytes` (trailing bytes are a ProtocolError).
Value decode(std::string_view bytes, const Type& t, const DecodeLimits& limits = {});

}  // namespace anv1::nao
