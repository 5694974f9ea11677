// The qi value codec. Every read is bounds-checked against the bytes left, so a hostile length or
// count fails with ProtocolError instead of allocating.
#include "anv1/nao/codec.hpp"

#include <cstring>

#include "anv1/nao/errors.hpp"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the qi wire format is little-endian; so must the host be");

namespace anv1::nao {

using Kind = Type::Kind;

// ---------------------------------------------------------------------------------------------
// Encoding

namespace {

[[noreturn]] void type_error(const std::string& want, const Value& got) {
  throw ProtocolError("expected " + want + ", got a value of type '" + got.type().signature() + "'");
}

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
  IntegerRange r = integer_range(k);
  std::uint64_t bits = 0;
  bool fits = true;
  if (st.is_integer() && !is_signed_integer(st.kind)) {
    bits = u.to_uint();
    fits = bits <= r.max;
  } else {
    std::int64_t x = u.to_int();
    fits = x >= r.min && (x < 0 || static_cast<std::uint64_t>(x) <= r.max);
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

// Builds each Value's representation in place (it is Value's friend): the decoded value keeps the
// exact wire type, which no public constructor would do for every kind.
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
