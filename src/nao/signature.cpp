// qi type signatures: the parser (bounded in depth) and the printer.
#include "anv1/nao/signature.hpp"

#include <limits>
#include <stdexcept>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

using Kind = Type::Kind;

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

bool is_signed_integer(Kind k) {
  return k == Kind::Int8 || k == Kind::Int16 || k == Kind::Int32 || k == Kind::Int64;
}

IntegerRange integer_range(Kind k) {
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
    default: throw std::logic_error("integer_range: not an integer kind");
  }
}

}  // namespace anv1::nao
