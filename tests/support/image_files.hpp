#pragma once
// Image files built byte by byte for the tests of what a reader refuses before decoding.
#include <cstdint>
#include <string>

namespace anv1::test {

/// A PNG that declares w x h 8-bit grey pixels and holds none: signature, IHDR (its CRC zero: the
/// size is read before any check of it), then zeros.
inline std::string png_declaring(std::uint32_t w, std::uint32_t h) {
  std::string b = "\x89PNG\r\n\x1a\n";
  b += std::string("\0\0\0\x0d", 4) + "IHDR";
  for (std::uint32_t v : {w, h})
    for (int shift = 24; shift >= 0; shift -= 8) b += static_cast<char>((v >> shift) & 0xFF);
  return b + std::string("\x08\x00\x00\x00\x00", 5) + std::string(68, '\0');
}

}  // namespace anv1::test
