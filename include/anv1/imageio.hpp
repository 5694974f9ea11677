#pragma once
/// \file Image files and resizing for anv1::Image: the one place that reads and writes pictures (PNG
/// out; PNG, JPEG and the other formats OpenCV decodes in). OpenCV stays inside the implementation.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "anv1/core/image.hpp"

namespace anv1 {

/// The most pixels (width x height) an image read here may have: 8192 x 8192. A small file can
/// declare far more (an 875 KB PNG of 30000 x 30000 grey decodes to 900 MB), so the bound is checked
/// from the file's header before anything is decoded.
constexpr std::uint64_t kMaxImagePixels = 8192ULL * 8192ULL;

/// Width and height as an image file's header states them (PNG, JPEG, BMP, PNM, WebP), without
/// decoding; empty for another format or a header cut short.
std::optional<std::pair<std::uint64_t, std::uint64_t>> image_header_size(std::string_view bytes);

/// Reads an image file as 8-bit RGB (3 channels), gray (1) or RGBA (4), as stored; gray + alpha keeps
/// the gray, 16-bit files are scaled to 8 bits. Throws ImageError naming the file when it is missing,
/// not a regular file, larger than 256 MiB, more than kMaxImagePixels (from the header, or for a format
/// image_header_size does not read, after decoding), cut short (a truncated PNG or JPEG), or not a
/// decodable image.
Image read_image(const std::filesystem::path& path);

/// Decodes image file bytes (see read_image); `what` names them in errors.
Image decode_image(const std::string& bytes, const std::string& what);

/// Writes `image` as PNG, atomically (a temporary file renamed over `path`). Throws ImageError when
/// the image breaks its invariant or the file cannot be written (a missing folder included).
void write_png(const Image& image, const std::filesystem::path& path);

/// The PNG file bytes of `image`.
std::string encode_png(const Image& image);

/// Resizes by area averaging: each output pixel is the mean of the input pixels it covers (a box
/// filter for whole-number factors, as a camera's downscaler does), rounded to nearest. The one resize
/// of the project (LocNet's input, the NAO simulator's smaller resolutions). Upscaling falls back to
/// bilinear interpolation. Throws ImageError for an invalid image or a size below 1.
Image resize_area(const Image& image, int width, int height);

/// Enlarges by a whole factor, each pixel becoming a factor x factor block (for pictures people look at).
Image enlarge(const Image& image, int factor);

/// Turns OpenCV's own log off for the whole process (its "[ERROR:0@0.007] global net_impl.cpp ..." and
/// "[ WARN:0] ..." lines on stderr, e.g. from DNN or videoio). Every failure still reaches the caller as
/// an exception that carries OpenCV's message, so a program that prints its errors in one line (the
/// anv1 CLI) calls this once at start.
void silence_opencv_log();

/// The same pixels with 3 channels: gray is repeated, alpha dropped.
Image to_rgb(const Image& image);

}  // namespace anv1
