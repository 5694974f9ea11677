// The qi value codec. Every read is bounds-checked against the bytes left, so a hostile length or
// count fails with ProtocolError instead of allocating.
#include "anv1/nao/value.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "anv1/nao/errors.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the qi wire format is little-endian; so must the host be");

namespace anv1::nao {

using Kind = Type::Kind;

// ---------------------------------------------------------------------------------------------
// Signatures

namespace {

bool is_scalar_char(char c) {
  switch (c) {
    case 'v': case 'b': case 'c': case 'C': case 'w': case 'W': case 'i': case 'I': case 'l':
    case 'L': case 'f': case 'd': case 's': case 'r': case 'm': case 'o': case 'X':
      return true;
    default:
      return false;
  }
}

class SigParser {
 public:
  explicit SigParser(std::string_view s) : s_(s) {}

  Type parse_all() {
    if (s_.empty()) throw ProtocolError("empty type signature");
    Type t = parse(0);
    if (pos_ != s_.size()) fail("trailing characters");
    return t;
  }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw ProtocolError("malformed type signature '" + std::string(s_.substr(0, 200)) + "': " + why +
                        " at offset " + std::to_string(pos_));
  }
  char peek() const { return pos_ < s_.size() ? s_[pos_] : '\0'; }

  Type parse(int depth) {
    if (depth > 64) fail("nested too deeply");
    if (pos_ >= s_.size()) fail("unexpected end");
    char c = s_[pos_++];
    Type t;
    if (is_scalar_char(c)) {
      t.kind = static_cast<Kind>(c);
    } else if (c == '[') {
      t.kind = Kind::List;
      t.children.push_back(parse(depth + 1));
      if (peek() != ']') fail("expected ']'");
      ++pos_;
    } else if (c == '{') {
      t.kind = Kind::Map;
      t.children.push_back(parse(depth + 1));
      t.children.push_back(parse(depth + 1));
      if (peek() != '}') fail("expected '}'");
      ++pos_;
    } else if (c == '(') {
      t.kind = Kind::Tuple;
      while (peek() != ')') {
        if (pos_ >= s_.size()) fail("expected ')'");
        t.children.push_back(parse(depth + 1));
      }
      ++pos_;
    } else if (c == '+') {
      t.kind = Kind::Optional;
      t.children.push_back(parse(depth + 1));
    } else {
      --pos_;
      fail(std::string("unknown type character '") + c + "'");
    }
    if (peek() == '<') parse_annotation(t);
    return t;
  }

  // `<Name,field,...>`; nested brackets inside are skipped (they can only be text).
  void parse_annotation(Type& t) {
    std::size_t start = ++pos_;
    int level = 1;
    while (pos_ < s_.size() && level > 0) {
      if (s_[pos_] == '<') ++level;
      if (s_[pos_] == '>') --level;
      ++pos_;
    }
    if (level != 0) fail("unterminated annotation");
    if (t.kind != Kind::Tuple) return;  // only tuples carry names; anything else is decoration
    std::string_view body = s_.substr(start, pos_ - 1 - start);
    std::vector<std::string> parts;
    std::size_t b = 0;
    while (true) {
      std::size_t comma = body.find(',', b);
      parts.emplace_back(body.substr(b, comma == std::string_view::npos ? std::string_view::npos : comma - b));
      if (comma == std::string_view::npos) break;
      b = comma + 1;
    }
    t.name = parts.front();
    t.field_names.assign(parts.begin() + 1, parts.end());
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

}  // namespace

Type Type::parse(std::string_view signature) { return SigParser(signature).parse_all(); }

std::string Type::signature() const {
  switch (kind) {
    case Kind::List: return "[" + children.at(0).signature() + "]";
    case Kind::Map: return "{" + children.at(0).signature() + children.at(1).signature() + "}";
    case Kind::Optional: return "+" + children.at(0).signature();
    case Kind::Tuple: {
      std::string s = "(";
      for (const Type& c : children) s += c.signature();
      s += ")";
      if (!name.empty() || !field_names.empty()) {
        s += "<" + name;
        for (const std::string& f : field_names) s += "," + f;
        s += ">";
      }
      return s;
    }
    default: return std::string(1, static_cast<char>(kind));
  }
}

bool Type::is_integer() const {
  switch (kind) {
    case Kind::Int8: case Kind::UInt8: case Kind::Int16: case Kind::UInt16: case Kind::Int32:
    case Kind::UInt32: case Kind::Int64: case Kind::UInt64:
      return true;
    default:
      return false;
  }
}

bool Type::is_float() const { return kind == Kind::Float || kind == Kind::Double; }

Type Type::of(Kind k) {
  if (k == Kind::List || k == Kind::Map || k == Kind::Tuple || k == Kind::Optional)
    throw std::invalid_argument("Type::of: kind must be a scalar kind; use list/map/tuple/optional");
  Type t;
  t.kind = k;
  return t;
}
Type Type::list(Type element) {
  Type t;
  t.kind = Kind::List;
  t.children.push_back(std::move(element));
  return t;
}
Type Type::map(Type key, Type value) {
  Type t;
  t.kind = Kind::Map;
  t.children.push_back(std::move(key));
  t.children.push_back(std::move(value));
  return t;
}
Type Type::tuple(std::vector<Type> fields, std::string n, std::vector<std::string> names) {
  Type t;
  t.kind = Kind::Tuple;
  t.children = std::move(fields);
  t.name = std::move(n);
  t.field_names = std::move(names);
  return t;
}
Type Type::optional(Type inner) {
  Type t;
  t.kind = Kind::Optional;
  t.children.push_back(std::move(inner));
  return t;
}

bool Type::same_shape(const Type& o) const {
  if (kind != o.kind || children.size() != o.children.size()) return false;
  for (std::size_t k = 0; k < children.size(); ++k)
    if (!children[k].same_shape(o.children[k])) return false;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Values

namespace {

struct IntRange {
  std::int64_t lo;
  std::uint64_t hi;
};

IntRange range_of(Kind k) {
  switch (k) {
    case Kind::Int8: return {-128, 127};
    case Kind::UInt8: return {0, 255};
    case Kind::Int16: return {-32768, 32767};
    case Kind::UInt16: return {0, 65535};
    case Kind::Int32: return {std::numeric_limits<std::int32_t>::min(), 2147483647u};
    case Kind::UInt32: return {0, 4294967295u};
    case Kind::Int64: return {std::numeric_limits<std::int64_t>::min(),
                              static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())};
    case Kind::UInt64: return {0, std::numeric_limits<std::uint64_t>::max()};
    default: throw std::logic_error("range_of: not an integer kind");
  }
}

bool is_signed_kind(Kind k) {
  return k == Kind::Int8 || k == Kind::Int16 || k == Kind::Int32 || k == Kind::Int64;
}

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
  IntRange r = range_of(kind);
  if (x < r.lo || (x >= 0 && static_cast<std::uint64_t>(x) > r.hi))
    throw ProtocolError("integer " + std::to_string(x) + " does not fit type '" + t.signature() + "'");
  Value v;
  v.type_ = t;
  if (is_signed_kind(kind))
    v.scalar_.i = x;
  else
    v.scalar_.u = static_cast<std::uint64_t>(x);
  return v;
}

Value Value::unsigned_integer(Kind kind, std::uint64_t x) {
  Type t = Type::of(kind);
  if (!t.is_integer()) throw std::invalid_argument("Value::unsigned_integer: kind must be an integer kind");
  if (x > range_of(kind).hi)
    throw ProtocolError("integer " + std::to_string(x) + " does not fit type '" + t.signature() + "'");
  Value v;
  v.type_ = t;
  if (is_signed_kind(kind))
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
    return is_signed_kind(t.kind) ? static_cast<double>(v.scalar_.i) : static_cast<double>(v.scalar_.u);
  type_error("a number", v);
}

std::int64_t Value::to_int() const {
  const Value& v = unwrap();
  const Type& t = v.type_;
  if (t.kind == Kind::Bool) return v.scalar_.b ? 1 : 0;
  if (t.is_integer()) {
    if (is_signed_kind(t.kind)) return v.scalar_.i;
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
  if (t.is_integer() && !is_signed_kind(t.kind)) return v.scalar_.u;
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
      if (type_.is_integer()) return is_signed_kind(type_.kind) ? std::to_string(scalar_.i) : std::to_string(scalar_.u);
      return "<" + type_.signature() + ">";
  }
}

// ---------------------------------------------------------------------------------------------
// Encoding

namespace {

template <typename T>
void put_le(std::string& out, T x) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &x, sizeof(T));  // the wire is little-endian, as is every host we build for
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}
static_assert(sizeof(float) == 4 && sizeof(double) == 8, "IEEE-754 floats expected");

void put_u32(std::string& out, std::size_t n, const char* what) {
  if (n > 0xffffffffu) throw ProtocolError(std::string(what) + " too long to encode");
  put_le<std::uint32_t>(out, static_cast<std::uint32_t>(n));
}

void put_int(std::string& out, Kind k, const Value& u) {
  if (!u.is_number()) type_error("a number for '" + std::string(1, static_cast<char>(k)) + "'", u);
  const Type& st = u.type();
  IntRange r = range_of(k);
  std::uint64_t bits = 0;
  bool fits = true;
  if (st.is_integer() && !is_signed_kind(st.kind)) {
    bits = u.to_uint();
    fits = bits <= r.hi;
  } else {
    std::int64_t x = u.to_int();
    fits = x >= r.lo && (x < 0 || static_cast<std::uint64_t>(x) <= r.hi);
    bits = static_cast<std::uint64_t>(x);  // two's complement; the low bytes are the narrow value
  }
  if (!fits) throw ProtocolError("number " + u.to_text() + " does not fit type '" + std::string(1, static_cast<char>(k)) + "'");
  switch (k) {
    case Kind::Int8: case Kind::UInt8: put_le<std::uint8_t>(out, static_cast<std::uint8_t>(bits)); break;
    case Kind::Int16: case Kind::UInt16: put_le<std::uint16_t>(out, static_cast<std::uint16_t>(bits)); break;
    case Kind::Int32: case Kind::UInt32: put_le<std::uint32_t>(out, static_cast<std::uint32_t>(bits)); break;
    default: put_le<std::uint64_t>(out, bits); break;
  }
}

void encode_impl(const Value& v, const Type& t, std::string& out, int depth) {
  if (depth > 64) throw ProtocolError("value nested too deeply to encode");
  if (t.kind == Kind::Dynamic) {
    const Value& inner = v.unwrap();
    if (inner.type().kind == Kind::Dynamic) {  // an empty dynamic: sent as void
      put_u32(out, 1, "signature");
      out += 'v';
      return;
    }
    std::string sig = inner.type().signature();
    put_u32(out, sig.size(), "signature");
    out += sig;
    encode_impl(inner, inner.type(), out, depth + 1);
    return;
  }
  const Value& u = v.unwrap();
  const Kind src = u.type().kind;
  switch (t.kind) {
    case Kind::Void: return;
    case Kind::Bool:
      if (src == Kind::Bool)
        out += static_cast<char>(u.to_bool() ? 1 : 0);
      else if (u.type().is_integer() && (u.to_int() == 0 || u.to_int() == 1))
        out += static_cast<char>(u.to_int());
      else
        type_error("a bool", u);
      return;
    case Kind::Int8: case Kind::UInt8: case Kind::Int16: case Kind::UInt16: case Kind::Int32:
    case Kind::UInt32: case Kind::Int64: case Kind::UInt64:
      put_int(out, t.kind, u);
      return;
    case Kind::Float:
      if (!u.is_number()) type_error("a number for 'f'", u);
      put_le<float>(out, static_cast<float>(u.to_double()));
      return;
    case Kind::Double:
      if (!u.is_number()) type_error("a number for 'd'", u);
      put_le<double>(out, u.to_double());
      return;
    case Kind::String:
    case Kind::Raw: {
      const std::string& b = u.to_bytes();
      put_u32(out, b.size(), "string");
      out += b;
      return;
    }
    case Kind::List: {
      if (src != Kind::List && src != Kind::Tuple) type_error("a list for '" + t.signature() + "'", u);
      const auto& items = u.items();
      put_u32(out, items.size(), "list");
      for (const Value& e : items) encode_impl(e, t.children[0], out, depth + 1);
      return;
    }
    case Kind::Map: {
      const auto& es = u.entries();
      put_u32(out, es.size(), "map");
      for (const auto& kv : es) {
        encode_impl(kv.first, t.children[0], out, depth + 1);
        encode_impl(kv.second, t.children[1], out, depth + 1);
      }
      return;
    }
    case Kind::Tuple: {
      if (src != Kind::Tuple && src != Kind::List) type_error("a tuple for '" + t.signature() + "'", u);
      const auto& fs = u.items();
      if (fs.size() != t.children.size())
        throw ProtocolError("tuple of " + std::to_string(fs.size()) + " fields does not fit '" + t.signature() + "'");
      for (std::size_t k = 0; k < fs.size(); ++k) encode_impl(fs[k], t.children[k], out, depth + 1);
      return;
    }
    case Kind::Optional: {
      const Value* content = nullptr;
      if (src == Kind::Optional)
        content = u.optional_value();
      else if (src != Kind::Void)
        content = &u;
      out += static_cast<char>(content ? 1 : 0);
      if (content) encode_impl(*content, t.children[0], out, depth + 1);
      return;
    }
    default:
      throw ProtocolError("cannot encode values of type '" + t.signature() + "'");
  }
}

}  // namespace

void encode(const Value& v, const Type& t, std::string& out) { encode_impl(v, t, out, 0); }
std::string encode(const Value& v, const Type& t) {
  std::string out;
  encode_impl(v, t, out, 0);
  return out;
}
std::string encode(const Value& v) { return encode(v, v.type()); }

// ---------------------------------------------------------------------------------------------
// Decoding

class Decoder {
 public:
  Decoder(std::string_view b, const DecodeLimits& l) : b_(b), limits_(l) {}

  Value value(const Type& t, int depth) {
    if (depth > limits_.max_depth) fail("value nested deeper than " + std::to_string(limits_.max_depth));
    Value v;
    v.type_ = t;
    switch (t.kind) {
      case Kind::Void: return v;
      case Kind::Bool: {
        std::uint8_t x = get<std::uint8_t>();
        v.scalar_.b = x != 0;
        return v;
      }
      case Kind::Int8: v.scalar_.i = get<std::int8_t>(); return v;
      case Kind::UInt8: v.scalar_.u = get<std::uint8_t>(); return v;
      case Kind::Int16: v.scalar_.i = get<std::int16_t>(); return v;
      case Kind::UInt16: v.scalar_.u = get<std::uint16_t>(); return v;
      case Kind::Int32: v.scalar_.i = get<std::int32_t>(); return v;
      case Kind::UInt32: v.scalar_.u = get<std::uint32_t>(); return v;
      case Kind::Int64: v.scalar_.i = get<std::int64_t>(); return v;
      case Kind::UInt64: v.scalar_.u = get<std::uint64_t>(); return v;
      case Kind::Float: v.scalar_.d = get<float>(); return v;
      case Kind::Double: v.scalar_.d = get<double>(); return v;
      case Kind::String:
      case Kind::Raw: {
        std::uint32_t n = get<std::uint32_t>();
        need(n, "string");
        v.bytes_.assign(b_.data() + pos_, n);
        pos_ += n;
        return v;
      }
      case Kind::List: {
        std::uint32_t n = count(t.children[0], "list");
        v.items_.reserve(n);
        for (std::uint32_t k = 0; k < n; ++k) v.items_.push_back(value(t.children[0], depth + 1));
        return v;
      }
      case Kind::Map: {
        Type pair = Type::tuple({t.children[0], t.children[1]});
        std::uint32_t n = count(pair, "map");
        v.entries_.reserve(n);
        for (std::uint32_t k = 0; k < n; ++k) {
          Value key = value(t.children[0], depth + 1);
          Value val = value(t.children[1], depth + 1);
          v.entries_.emplace_back(std::move(key), std::move(val));
        }
        return v;
      }
      case Kind::Tuple:
        v.items_.reserve(t.children.size());
        for (const Type& f : t.children) v.items_.push_back(value(f, depth + 1));
        return v;
      case Kind::Optional:
        if (get<std::uint8_t>() != 0) v.items_.push_back(value(t.children[0], depth + 1));
        return v;
      case Kind::Dynamic: {
        std::uint32_t n = get<std::uint32_t>();
        if (n > limits_.max_signature_bytes) fail("dynamic signature of " + std::to_string(n) + " bytes");
        need(n, "dynamic signature");
        std::string_view sig(b_.data() + pos_, n);
        pos_ += n;
        Type inner = Type::parse(sig);
        v.items_.push_back(value(inner, depth + 1));
        return v;
      }
      default:
        fail("cannot decode values of type '" + t.signature() + "'");
    }
  }

  std::size_t pos() const { return pos_; }

 private:
  [[noreturn]] void fail(const std::string& why) const {
    throw ProtocolError("cannot decode value: " + why + " (at byte " + std::to_string(pos_) + " of " +
                        std::to_string(b_.size()) + ")");
  }
  void need(std::size_t n, const char* what) const {
    if (n > b_.size() - pos_)
      fail(std::string(what) + " of " + std::to_string(n) + " bytes runs past the end");
  }
  template <typename T>
  T get() {
    need(sizeof(T), "number");
    T x;
    std::memcpy(&x, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return x;
  }
  // A count is believable only if the bytes left can hold that many elements of the smallest size.
  std::uint32_t count(const Type& element, const char* what) {
    std::uint32_t n = get<std::uint32_t>();
    std::size_t m = min_size(element, 0);
    if (m == 0) {
      if (n > limits_.max_zero_size_elements) fail(std::string(what) + " of " + std::to_string(n) + " empty elements");
    } else if (n > (b_.size() - pos_) / m) {
      fail(std::string(what) + " of " + std::to_string(n) + " elements runs past the end");
    }
    return n;
  }
  static std::size_t min_size(const Type& t, int depth) {
    if (depth > 64) return 0;
    switch (t.kind) {
      case Kind::Void: return 0;
      case Kind::Bool: case Kind::Int8: case Kind::UInt8: case Kind::Optional: return 1;
      case Kind::Int16: case Kind::UInt16: return 2;
      case Kind::Int32: case Kind::UInt32: case Kind::Float: case Kind::String: case Kind::Raw:
      case Kind::List: case Kind::Map: return 4;
      case Kind::Int64: case Kind::UInt64: case Kind::Double: return 8;
      case Kind::Dynamic: return 5;
      case Kind::Tuple: {
        std::size_t s = 0;
        for (const Type& c : t.children) s += min_size(c, depth + 1);
        return s;
      }
      default: return 0;
    }
  }

  std::string_view b_;
  const DecodeLimits& limits_;
  std::size_t pos_ = 0;
};

Value decode_prefix(std::string_view bytes, const Type& t, std::size_t& consumed, const DecodeLimits& limits) {
  Decoder d(bytes, limits);
  Value v = d.value(t, 0);
  consumed = d.pos();
  return v;
}

Value decode(std::string_view bytes, const Type& t, const DecodeLimits& limits) {
  std::size_t consumed = 0;
  Value v = decode_prefix(bytes, t, consumed, limits);
  if (consumed != bytes.size())
    throw ProtocolError("cannot decode value: " + std::to_string(bytes.size() - consumed) +
                        " trailing bytes after a value of type '" + t.signature() + "'");
  return v;
}

}  // namespace anv1::nao
