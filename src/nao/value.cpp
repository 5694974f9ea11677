// qi values: construction and the robust accessors that look through dynamics and accept any
// numeric width, because robots and libqi pick widths freely.
#include "anv1/nao/value.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

namespace {

[[noreturn]] void type_error(const std::string& want, const Value& got) {
  throw ProtocolError("expected " + want + ", got a value of type '" + got.type().signature() + "'");
}

}  // namespace

Value::Value(bool b) {
  type_.kind = Kind::Bool;
  scalar_.b = b;
}
Value::Value(std::int32_t x) {
  type_.kind = Kind::Int32;
  scalar_.i = x;
}
Value::Value(std::uint32_t x) {
  type_.kind = Kind::UInt32;
  scalar_.u = x;
}
Value::Value(std::int64_t x) {
  type_.kind = Kind::Int64;
  scalar_.i = x;
}
Value::Value(std::uint64_t x) {
  type_.kind = Kind::UInt64;
  scalar_.u = x;
}
Value::Value(float x) {
  type_.kind = Kind::Float;
  scalar_.d = x;
}
Value::Value(double x) {
  type_.kind = Kind::Double;
  scalar_.d = x;
}
Value::Value(const char* s) : Value(std::string(s)) {}
Value::Value(std::string s) {
  type_.kind = Kind::String;
  bytes_ = std::move(s);
}

Value Value::integer(Kind kind, std::int64_t x) {
  Type t = Type::of(kind);
  if (!t.is_integer()) throw std::invalid_argument("Value::integer: kind must be an integer kind");
  IntegerRange r = integer_range(kind);
  if (x < r.min || (x >= 0 && static_cast<std::uint64_t>(x) > r.max))
    throw ProtocolError("integer " + std::to_string(x) + " does not fit type '" + t.signature() + "'");
  Value v;
  v.type_ = t;
  if (is_signed_integer(kind))
    v.scalar_.i = x;
  else
    v.scalar_.u = static_cast<std::uint64_t>(x);
  return v;
}

Value Value::unsigned_integer(Kind kind, std::uint64_t x) {
  Type t = Type::of(kind);
  if (!t.is_integer()) throw std::invalid_argument("Value::unsigned_integer: kind must be an integer kind");
  if (x > integer_range(kind).max)
    throw ProtocolError("integer " + std::to_string(x) + " does not fit type '" + t.signature() + "'");
  Value v;
  v.type_ = t;
  if (is_signed_integer(kind))
    v.scalar_.i = static_cast<std::int64_t>(x);
  else
    v.scalar_.u = x;
  return v;
}

Value Value::raw(std::string bytes) {
  Value v;
  v.type_.kind = Kind::Raw;
  v.bytes_ = std::move(bytes);
  return v;
}

Value Value::list(Type element, std::vector<Value> items) {
  Value v;
  v.type_ = Type::list(std::move(element));
  v.items_ = std::move(items);
  return v;
}

Value Value::strings(const std::vector<std::string>& items) {
  std::vector<Value> v;
  v.reserve(items.size());
  for (const auto& s : items) v.emplace_back(s);
  return list(Type::of(Kind::String), std::move(v));
}

Value Value::floats(const std::vector<float>& items) {
  std::vector<Value> v;
  v.reserve(items.size());
  for (float f : items) v.emplace_back(f);
  return list(Type::of(Kind::Float), std::move(v));
}

Value Value::map(Type key, Type value, std::vector<std::pair<Value, Value>> entries) {
  Value v;
  v.type_ = Type::map(std::move(key), std::move(value));
  v.entries_ = std::move(entries);
  return v;
}

Value Value::tuple(std::vector<Value> fields, std::string name, std::vector<std::string> field_names) {
  std::vector<Type> types;
  types.reserve(fields.size());
  for (const Value& f : fields) types.push_back(f.type());
  Value v;
  v.type_ = Type::tuple(std::move(types), std::move(name), std::move(field_names));
  v.items_ = std::move(fields);
  return v;
}

Value Value::dynamic(Value inner) {
  Value v;
  v.type_.kind = Kind::Dynamic;
  v.items_.push_back(std::move(inner));
  return v;
}

Value Value::optional(Type inner, std::optional<Value> content) {
  Value v;
  v.type_ = Type::optional(std::move(inner));
  if (content) v.items_.push_back(std::move(*content));
  return v;
}

const Value& Value::unwrap() const {
  const Value* v = this;
  while (v->type_.kind == Kind::Dynamic && !v->items_.empty()) v = &v->items_.front();
  return *v;
}

bool Value::is_number() const {
  const Type& t = unwrap().type_;
  return t.is_integer() || t.is_float() || t.kind == Kind::Bool;
}
bool Value::is_bytes() const {
  Kind k = unwrap().type_.kind;
  return k == Kind::String || k == Kind::Raw;
}
bool Value::is_sequence() const {
  Kind k = unwrap().type_.kind;
  return k == Kind::List || k == Kind::Tuple;
}
bool Value::is_void() const {
  const Value& v = unwrap();
  return v.type_.kind == Kind::Void || (v.type_.kind == Kind::Dynamic && v.items_.empty());
}

double Value::to_double() const {
  const Value& v = unwrap();
  const Type& t = v.type_;
  if (t.is_float()) return v.scalar_.d;
  if (t.kind == Kind::Bool) return v.scalar_.b ? 1.0 : 0.0;
  if (t.is_integer())
    return is_signed_integer(t.kind) ? static_cast<double>(v.scalar_.i) : static_cast<double>(v.scalar_.u);
  type_error("a number", v);
}

std::int64_t Value::to_int() const {
  const Value& v = unwrap();
  const Type& t = v.type_;
  if (t.kind == Kind::Bool) return v.scalar_.b ? 1 : 0;
  if (t.is_integer()) {
    if (is_signed_integer(t.kind)) return v.scalar_.i;
    if (v.scalar_.u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      throw ProtocolError("unsigned integer " + std::to_string(v.scalar_.u) + " exceeds int64");
    return static_cast<std::int64_t>(v.scalar_.u);
  }
  if (t.is_float()) {
    double d = v.scalar_.d;
    if (!std::isfinite(d) || d != std::floor(d) || d < -9.2e18 || d > 9.2e18)
      throw ProtocolError("expected an integer, got the non-integral number " + std::to_string(d));
    return static_cast<std::int64_t>(d);
  }
  type_error("an integer", v);
}

std::uint64_t Value::to_uint() const {
  const Value& v = unwrap();
  const Type& t = v.type_;
  if (t.is_integer() && !is_signed_integer(t.kind)) return v.scalar_.u;
  std::int64_t x = v.to_int();
  if (x < 0) throw ProtocolError("expected a non-negative integer, got " + std::to_string(x));
  return static_cast<std::uint64_t>(x);
}

bool Value::to_bool() const {
  const Value& v = unwrap();
  if (v.type_.kind == Kind::Bool) return v.scalar_.b;
  return v.to_double() != 0.0;
}

std::string Value::to_bytes() && { return static_cast<const Value&>(*this).to_bytes(); }

const std::string& Value::to_bytes() const& {
  const Value& v = unwrap();
  if (v.type_.kind != Kind::String && v.type_.kind != Kind::Raw) type_error("a string or raw bytes", v);
  return v.bytes_;
}

std::vector<Value> Value::items() && { return static_cast<const Value&>(*this).items(); }

const std::vector<Value>& Value::items() const& {
  const Value& v = unwrap();
  if (v.type_.kind != Kind::List && v.type_.kind != Kind::Tuple) type_error("a list or tuple", v);
  return v.items_;
}

std::vector<std::pair<Value, Value>> Value::entries() && { return static_cast<const Value&>(*this).entries(); }

const std::vector<std::pair<Value, Value>>& Value::entries() const& {
  const Value& v = unwrap();
  if (v.type_.kind != Kind::Map) type_error("a map", v);
  return v.entries_;
}

const Value* Value::find(std::string_view key) const {
  for (const auto& kv : entries())
    if (kv.first.is_bytes() && kv.first.to_bytes() == key) return &kv.second;
  return nullptr;
}

const Value* Value::optional_value() const {
  const Value& v = unwrap();
  if (v.type_.kind != Kind::Optional) type_error("an optional", v);
  return v.items_.empty() ? nullptr : &v.items_.front();
}

std::string Value::to_text() const {
  std::ostringstream os;
  switch (type_.kind) {
    case Kind::Void: return "void";
    case Kind::Bool: return scalar_.b ? "true" : "false";
    case Kind::Float:
    case Kind::Double: os << scalar_.d; return os.str();
    case Kind::String: return "\"" + bytes_ + "\"";
    case Kind::Raw: return "<raw " + std::to_string(bytes_.size()) + " bytes>";
    case Kind::Dynamic: return items_.empty() ? "void" : items_.front().to_text();
    case Kind::Optional: return items_.empty() ? "none" : items_.front().to_text();
    case Kind::List:
    case Kind::Tuple: {
      std::string s = type_.kind == Kind::List ? "[" : "(";
      for (std::size_t k = 0; k < items_.size(); ++k) {
        if (k) s += ", ";
        if (k >= 32) {
          s += "... " + std::to_string(items_.size() - k) + " more";
          break;
        }
        s += items_[k].to_text();
      }
      return s + (type_.kind == Kind::List ? "]" : ")");
    }
    case Kind::Map: {
      std::string s = "{";
      for (std::size_t k = 0; k < entries_.size(); ++k) {
        if (k) s += ", ";
        s += entries_[k].first.to_text() + ": " + entries_[k].second.to_text();
      }
      return s + "}";
    }
    default:
      if (type_.is_integer()) return is_signed_integer(type_.kind) ? std::to_string(scalar_.i) : std::to_string(scalar_.u);
      return "<" + type_.signature() + ">";
  }
}

}  // namespace anv1::nao
