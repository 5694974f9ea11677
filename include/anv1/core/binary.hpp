#pragma once
/// \file Little-endian binary records: a writer, and a reader that never trusts a length field
/// (every read is bounds-checked, every count bounded by the bytes left before anything is allocated).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace anv1 {

/// A file whose contents are not what the format says: truncated, corrupted, of another kind.
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// 64-bit FNV-1a, used as a checksum that detects corrupted files.
inline std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

/// Appends little-endian values to a byte string.
class BinaryWriter {
 public:
  void u8(std::uint8_t v) { buf_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void i64(std::int64_t v) { put(static_cast<std::uint64_t>(v)); }
  void f32(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, 4);
    put(b);
  }
  void f64(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, 8);
    put(b);
  }
  void str(const std::string& s) {
    u64(s.size());
    buf_.append(s);
  }
  void f32s(const float* v, std::size_t n) {
    u64(n);
    for (std::size_t i = 0; i < n; ++i) f32(v[i]);
  }
  void f64s(const std::vector<double>& v) {
    u64(v.size());
    for (double d : v) f64(d);
  }
  const std::string& bytes() const { return buf_; }

 private:
  template <class T>
  void put(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) buf_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  }
  std::string buf_;
};

/// Reads what BinaryWriter wrote; throws FormatError (with `what` naming the file) on truncation or an
/// implausible length instead of reading past the end or allocating without bound.
class BinaryReader {
 public:
  /// Keeps its own copy of `bytes`, so that a temporary (a substr) may be passed.
  BinaryReader(std::string bytes, std::string what) : b_(std::move(bytes)), what_(std::move(what)) {}
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(b_[pos_++]);
  }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  std::int64_t i64() { return static_cast<std::int64_t>(get(8)); }
  float f32() {
    auto b = static_cast<std::uint32_t>(get(4));
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  }
  double f64() {
    std::uint64_t b = get(8);
    double v;
    std::memcpy(&v, &b, 8);
    return v;
  }
  std::string str() {
    std::size_t n = count(1);
    std::string s = b_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  std::vector<float> f32s() {
    std::size_t n = count(4);
    std::vector<float> v(n);
    for (auto& x : v) x = f32();
    return v;
  }
  std::vector<double> f64s() {
    std::size_t n = count(8);
    std::vector<double> v(n);
    for (auto& x : v) x = f64();
    return v;
  }
  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return b_.size() - pos_; }
  /// Throws unless every byte was consumed.
  void expect_end() const {
    if (pos_ != b_.size()) fail(std::to_string(b_.size() - pos_) + " unexpected trailing bytes");
  }
  [[noreturn]] void fail(const std::string& why) const { throw FormatError(what_ + ": " + why); }

 private:
  void need(std::size_t n) const {
    if (b_.size() - pos_ < n) fail("truncated at byte " + std::to_string(pos_));
  }
  // A count of elements of `elem` bytes each must fit in what is left of the file.
  std::size_t count(std::size_t elem) {
    std::uint64_t n = u64();
    if (n > remaining() / elem) fail("length " + std::to_string(n) + " exceeds the file at byte " + std::to_string(pos_));
    return static_cast<std::size_t>(n);
  }
  std::uint64_t get(std::size_t n) {
    need(n);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[pos_ + i])) << (8 * i);
    pos_ += n;
    return v;
  }
  std::string b_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace anv1
