#pragma once
/// \file A qi value: a tree of numbers, strings, raw bytes, lists, maps, tuples, optionals and
/// dynamics, each knowing its exact wire type. Layer 1 of the NAOqi client; the bytes are in
/// anv1/nao/codec.hpp, the wire format in docs/naoqi_protocol.md.
///
/// Readers use the robust accessors (to_double, to_int, to_bytes, items, ...) which look through
/// dynamics and accept any numeric width, because robots and libqi pick widths freely (libqi's
/// Python binding sends Python numbers inside dynamics as `l` and `d`).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "anv1/nao/signature.hpp"

namespace anv1::nao {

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
  friend class Decoder;  // the codec's decoder fills the representation in place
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

}  // namespace anv1::nao
