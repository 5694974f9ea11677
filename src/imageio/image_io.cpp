// Image files and resizing on OpenCV (see imageio.hpp). OpenCV holds BGR; anv1::Image holds RGB.
#include "anv1/imageio.hpp"

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "anv1/core/files.hpp"

namespace anv1 {
namespace {

// Files larger than this are not read: a 4096 x 4096 RGBA PNG is at most about 64 MiB.
constexpr std::uint64_t kMaxImageFileBytes = 256ULL << 20;

// A view of the image's bytes as a Mat (no copy).
cv::Mat view(const Image& image) {
  return cv::Mat(image.height, image.width, CV_8UC(image.channels), const_cast<std::uint8_t*>(image.data.data()));
}

Image from_mat(const cv::Mat& m) {
  Image out(m.cols, m.rows, m.channels());
  const std::size_t row = static_cast<std::size_t>(m.cols) * m.channels();
  for (int y = 0; y < m.rows; ++y) std::memcpy(out.data.data() + y * row, m.ptr<std::uint8_t>(y), row);
  return out;
}

// The decoders under cv::imdecode (libpng, libjpeg, ...) print their complaints on stderr themselves
// ("libpng error: PNG input buffer is incomplete"), besides OpenCV's answer. Runs `decode` with fd 2
// sent to a scratch file and returns what was printed, as one line, so that a failure becomes one
// ImageError that carries the reason and a success prints nothing. Serialised: fd 2 is the process's.
// (Other threads' stderr during a decode lands there too; anv1 prints nothing from other threads.)
// The scratch file is made once per process and emptied before each decode: creating one per call
// cost about a tenth of a 64x64 PNG's decode.
template <class F>
std::string quiet_stderr(F&& decode) {
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  static std::FILE* const sink = std::tmpfile();  // kept for the life of the process
  const int sink_fd = sink != nullptr ? ::fileno(sink) : -1;
  std::fflush(stderr);
  const int saved = sink_fd >= 0 && ::ftruncate(sink_fd, 0) == 0 && ::lseek(sink_fd, 0, SEEK_SET) == 0
                        ? ::dup(STDERR_FILENO)
                        : -1;
  if (saved < 0 || ::dup2(sink_fd, STDERR_FILENO) < 0) {
    // No scratch file: decode with stderr as it is rather than not at all.
    if (saved >= 0) ::close(saved);
    decode();
    return "";
  }
  auto restore = [&] {
    std::fflush(stderr);
    ::dup2(saved, STDERR_FILENO);
    ::close(saved);
  };
  try {
    decode();
  } catch (...) {
    restore();
    throw;
  }
  restore();
  // fd 2 shared the scratch file's offset: what was printed lies at [0, offset).
  std::string text;
  const off_t printed = ::lseek(sink_fd, 0, SEEK_CUR);
  if (printed > 0) {
    text.resize(static_cast<std::size_t>(std::min<off_t>(printed, 4096)));
    const ssize_t n = ::pread(sink_fd, &text[0], text.size(), 0);
    text.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
  }
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// A JPEG whose main scan has no end: entropy-coded data never holds an unstuffed marker, so the last
// start-of-scan (FF DA) must be followed by an end-of-image (FF D9). Checked on the bytes, before any
// decoding, because OpenCV's versions differ: 4.6 decodes a truncated file anyway (grey below the cut,
// no warning), 4.12 refuses it with no reason given.
bool jpeg_cut_short(const std::string& b) {
  if (b.size() < 3 || static_cast<unsigned char>(b[0]) != 0xFF || static_cast<unsigned char>(b[1]) != 0xD8) return false;
  const std::size_t scan = b.rfind("\xFF\xDA"), end = b.rfind("\xFF\xD9");
  return scan != std::string::npos && (end == std::string::npos || end < scan);
}

// "is 30000x30000 pixels, more than the 67108864 (8192 x 8192) an image may have"
void check_pixels(std::uint64_t width, std::uint64_t height, const std::string& what) {
  if (width > 0 && height > kMaxImagePixels / width)
    throw ImageError(what + " is " + std::to_string(width) + "x" + std::to_string(height) + " pixels, more than the " +
                     std::to_string(kMaxImagePixels) + " (8192 x 8192) an image may have");
}

}  // namespace

Image decode_image(const std::string& bytes, const std::string& what) {
  if (bytes.empty()) throw ImageError(what + " is empty");
  const auto declared = image_header_size(bytes);
  if (declared) check_pixels(declared->first, declared->second, what);
  if (jpeg_cut_short(bytes)) throw ImageError(what + " is cut short (a JPEG without its end-of-image marker)");
  cv::Mat m;
  std::string said;
  try {
    said = quiet_stderr([&] {
      m = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<char*>(bytes.data())),
                       cv::IMREAD_UNCHANGED);
    });
  } catch (const cv::Exception& e) {
    throw ImageError(what + " cannot be decoded: " + e.msg);
  }
  if (m.empty())
    throw ImageError(what + " cannot be decoded (not an image, or damaged)" + (said.empty() ? "" : ": " + said));
  if (!declared) check_pixels(static_cast<std::uint64_t>(m.cols), static_cast<std::uint64_t>(m.rows), what);
  if (m.depth() == CV_16U) {
    cv::Mat m8;
    m.convertTo(m8, CV_8U, 1.0 / 257.0);
    m = m8;
  } else if (m.depth() != CV_8U) {
    throw ImageError(what + " has an unsupported pixel depth");
  }
  cv::Mat conv;
  switch (m.channels()) {
    case 1: conv = m; break;
    case 2: cv::extractChannel(m, conv, 0); break;  // gray + alpha: keep gray
    case 3: cv::cvtColor(m, conv, cv::COLOR_BGR2RGB); break;
    case 4: cv::cvtColor(m, conv, cv::COLOR_BGRA2RGBA); break;
    default: throw ImageError(what + " has " + std::to_string(m.channels()) + " channels");
  }
  return from_mat(conv);
}

Image read_image(const std::filesystem::path& path) {
  const std::string what = "image '" + path.string() + "'";
  std::string bytes;
  try {
    bytes = read_file(path, kMaxImageFileBytes);
  } catch (const FileError& e) {
    throw ImageError(what + ": " + e.reason());
  }
  return decode_image(bytes, what);
}

std::string encode_png(const Image& image) {
  image.validate("write_png");
  cv::Mat src = view(image), bgr;
  if (image.channels == 3)
    cv::cvtColor(src, bgr, cv::COLOR_RGB2BGR);
  else if (image.channels == 4)
    cv::cvtColor(src, bgr, cv::COLOR_RGBA2BGRA);
  else
    bgr = src;
  std::vector<unsigned char> buf;
  try {
    if (!cv::imencode(".png", bgr, buf)) throw ImageError("write_png: the PNG encoder failed");
  } catch (const cv::Exception& e) {
    throw ImageError("write_png: " + e.msg);
  }
  return std::string(buf.begin(), buf.end());
}

void write_png(const Image& image, const std::filesystem::path& path) {
  const std::string bytes = encode_png(image);
  try {
    atomic_write_file(path, bytes);
  } catch (const std::exception& e) {
    throw ImageError("cannot write '" + path.string() + "': " + e.what());
  }
}

Image resize_area(const Image& image, int width, int height) {
  image.validate("resize_area");
  if (width < 1 || height < 1)
    throw ImageError("resize_area: size must be >= 1, got " + std::to_string(width) + "x" + std::to_string(height));
  if (width == image.width && height == image.height) return image;
  cv::Mat out;
  cv::resize(view(image), out, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return from_mat(out);
}

Image enlarge(const Image& image, int factor) {
  image.validate("enlarge");
  if (factor < 1 || factor > 64) throw ImageError("enlarge: factor must be in 1..64, got " + std::to_string(factor));
  if (factor == 1) return image;
  cv::Mat out;
  cv::resize(view(image), out, cv::Size(image.width * factor, image.height * factor), 0, 0, cv::INTER_NEAREST);
  return from_mat(out);
}

void silence_opencv_log() { cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT); }

Image to_rgb(const Image& image) {
  image.validate("to_rgb");
  if (image.channels == 3) return image;
  cv::Mat out;
  cv::cvtColor(view(image), out, image.channels == 1 ? cv::COLOR_GRAY2RGB : cv::COLOR_RGBA2RGB);
  return from_mat(out);
}

}  // namespace anv1
