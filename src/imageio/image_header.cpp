// An image's width and height from the first bytes of its file, without decoding it (see imageio.hpp):
// the pixel bound is checked before a decoder allocates the pixels. Plain reads of each format's
// header, every offset checked against the bytes there are.
#include <cctype>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>

#include "anv1/imageio.hpp"

namespace anv1 {
namespace {

using Size = std::optional<std::pair<std::uint64_t, std::uint64_t>>;

std::uint32_t byte(std::string_view b, std::size_t i) { return static_cast<unsigned char>(b[i]); }
std::uint32_t be16(std::string_view b, std::size_t i) { return byte(b, i) << 8 | byte(b, i + 1); }
std::uint32_t be32(std::string_view b, std::size_t i) { return be16(b, i) << 16 | be16(b, i + 2); }
std::uint32_t le16(std::string_view b, std::size_t i) { return byte(b, i) | byte(b, i + 1) << 8; }
std::uint32_t le24(std::string_view b, std::size_t i) { return le16(b, i) | byte(b, i + 2) << 16; }
std::uint32_t le32(std::string_view b, std::size_t i) { return le16(b, i) | le16(b, i + 2) << 16; }

// PNG: the IHDR chunk comes first, width and height big-endian at 16 and 20.
Size png(std::string_view b) {
  if (b.size() < 24 || b.substr(12, 4) != "IHDR") return std::nullopt;
  return std::make_pair(std::uint64_t{be32(b, 16)}, std::uint64_t{be32(b, 20)});
}

// JPEG: the markers up to the first start-of-frame (SOF0..SOF15 but DHT C4, JPG C8, DAC CC).
Size jpeg(std::string_view b) {
  std::size_t i = 2;
  while (i + 4 <= b.size()) {
    if (byte(b, i) != 0xFF) return std::nullopt;
    const std::uint32_t marker = byte(b, i + 1);
    if (marker == 0xFF) {  // fill byte
      ++i;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length
      i += 2;
      continue;
    }
    if (marker == 0xDA || marker == 0xD9) return std::nullopt;  // scan or end before any frame
    const bool sof = marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (sof) {
      if (i + 9 > b.size()) return std::nullopt;
      return std::make_pair(std::uint64_t{be16(b, i + 7)}, std::uint64_t{be16(b, i + 5)});
    }
    i += 2 + be16(b, i + 2);
  }
  return std::nullopt;
}

// BMP: the DIB header's width and height (negative height: top-down rows).
Size bmp(std::string_view b) {
  if (b.size() < 26) return std::nullopt;
  const std::uint32_t dib = le32(b, 14);
  if (dib == 12) return std::make_pair(std::uint64_t{le16(b, 18)}, std::uint64_t{le16(b, 20)});
  const auto w = static_cast<std::int32_t>(le32(b, 18)), h = static_cast<std::int32_t>(le32(b, 22));
  const auto magnitude = [](std::int32_t v) { return v < 0 ? -static_cast<std::int64_t>(v) : static_cast<std::int64_t>(v); };
  return std::make_pair(static_cast<std::uint64_t>(magnitude(w)), static_cast<std::uint64_t>(magnitude(h)));
}

// PNM (P1..P6): two decimal numbers after the magic, between whitespace and # comments.
Size pnm(std::string_view b) {
  std::size_t i = 2;
  std::uint64_t v[2] = {0, 0};
  for (std::uint64_t& x : v) {
    while (i < b.size() && (std::isspace(static_cast<unsigned char>(b[i])) || b[i] == '#')) {
      if (b[i] == '#')
        while (i < b.size() && b[i] != '\n') ++i;
      else
        ++i;
    }
    const std::size_t start = i;
    while (i < b.size() && std::isdigit(static_cast<unsigned char>(b[i])) && i - start < 12) x = x * 10 + (b[i++] - '0');
    if (i == start) return std::nullopt;
  }
  return std::make_pair(v[0], v[1]);
}

// WebP: the first chunk, lossy (VP8), lossless (VP8L) or extended (VP8X).
Size webp(std::string_view b) {
  if (b.size() < 30) return std::nullopt;
  const std::string_view chunk = b.substr(12, 4);
  if (chunk == "VP8 ") return std::make_pair(std::uint64_t{le16(b, 26) & 0x3FFF}, std::uint64_t{le16(b, 28) & 0x3FFF});
  if (chunk == "VP8L") {
    const std::uint32_t bits = le32(b, 21);
    return std::make_pair(std::uint64_t{(bits & 0x3FFF) + 1}, std::uint64_t{((bits >> 14) & 0x3FFF) + 1});
  }
  if (chunk == "VP8X") return std::make_pair(std::uint64_t{le24(b, 24)} + 1, std::uint64_t{le24(b, 27)} + 1);
  return std::nullopt;
}

}  // namespace

std::optional<std::pair<std::uint64_t, std::uint64_t>> image_header_size(std::string_view b) {
  if (b.size() >= 8 && b.substr(0, 8) == "\x89PNG\r\n\x1a\n") return png(b);
  if (b.size() >= 3 && byte(b, 0) == 0xFF && byte(b, 1) == 0xD8 && byte(b, 2) == 0xFF) return jpeg(b);
  if (b.size() >= 2 && b.substr(0, 2) == "BM") return bmp(b);
  if (b.size() >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '6') return pnm(b);
  if (b.size() >= 12 && b.substr(0, 4) == "RIFF" && b.substr(8, 4) == "WEBP") return webp(b);
  return std::nullopt;
}

}  // namespace anv1
