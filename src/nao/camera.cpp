// ALVideoDevice's codes and image array, and the colour conversions.
#include "anv1/nao/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "anv1/core/validate.hpp"
#include "anv1/nao/errors.hpp"

namespace anv1::nao {

namespace {

std::uint8_t clamp_byte(double x) { return static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L)); }

// The code as the wire carries it.
std::int64_t code(ColorSpace c) { return static_cast<std::int64_t>(c); }

}  // namespace

bool is_known(Resolution r) {
  switch (r) {
    case Resolution::QQQQVGA: case Resolution::QQQVGA: case Resolution::QQVGA: case Resolution::QVGA:
    case Resolution::VGA:
      return true;
  }
  return false;
}

bool is_known(ColorSpace c) {
  switch (c) {
    case ColorSpace::Y: case ColorSpace::YUV422: case ColorSpace::RGB: case ColorSpace::BGR:
      return true;
  }
  return false;
}

std::pair<int, int> resolution_size(Resolution r) {
  switch (r) {
    case Resolution::QQQQVGA: return {40, 30};
    case Resolution::QQQVGA: return {80, 60};
    case Resolution::QQVGA: return {160, 120};
    case Resolution::QVGA: return {320, 240};
    case Resolution::VGA: return {640, 480};
  }
  throw std::invalid_argument("unknown NAOqi resolution code " + std::to_string(static_cast<int>(r)));
}

void CameraSettings::validate(const std::string& prefix) const {
  require(!name.empty(), prefix + ".name", "non-empty", "an empty name");
  require(camera == 0 || camera == 1, prefix + ".camera", "0 (top) or 1 (bottom)", format_number(camera));
  require(is_known(resolution), prefix + ".resolution",
          "8 (40x30), 7 (80x60), 0 (160x120), 1 (320x240) or 2 (640x480)",
          format_number(static_cast<int>(resolution)));
  require(is_known(color_space), prefix + ".color_space", "0 (Y), 9 (YUV422), 11 (RGB) or 13 (BGR)",
          format_number(static_cast<int>(color_space)));
  require_in(prefix + ".fps", fps, 1, 30);
}

Value alimage_value(const Image& rgb, ColorSpace cs, int camera, std::int64_t timestamp_us, const ImageFov& fov) {
  int layers = 0;
  std::string px = pack_image(rgb, cs, layers);
  std::vector<Value> f{Value(rgb.width),
                       Value(rgb.height),
                       Value(layers),
                       Value(static_cast<std::int32_t>(cs)),
                       Value(static_cast<std::int32_t>(timestamp_us / 1000000)),
                       Value(static_cast<std::int32_t>(timestamp_us % 1000000)),
                       Value::raw(std::move(px)),
                       Value(camera),
                       Value(fov.left),
                       Value(fov.top),
                       Value(fov.right),
                       Value(fov.bottom)};
  std::vector<Value> dyn;
  dyn.reserve(f.size());
  for (auto& x : f) dyn.push_back(Value::dynamic(std::move(x)));
  return Value::list(Type::of(Type::Kind::Dynamic), std::move(dyn));
}

Image image_from_alimage(const Value& v) {
  const auto& f = v.items();
  if (f.size() < 7) throw ProtocolError("ALImage with " + std::to_string(f.size()) + " fields, expected >= 7");
  const std::int64_t w = f[0].to_int(), h = f[1].to_int(), layers = f[2].to_int(), cs = f[3].to_int();
  const std::string& px = f[6].to_bytes();
  if (w < 1 || h < 1 || w > 8192 || h > 8192)
    throw ProtocolError("ALImage of " + std::to_string(w) + "x" + std::to_string(h) + " pixels");
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  if (layers < 1 || layers > 4 || px.size() != n * static_cast<std::size_t>(layers))
    throw ProtocolError("ALImage " + std::to_string(w) + "x" + std::to_string(h) + "x" + std::to_string(layers) +
                        " carries " + std::to_string(px.size()) + " bytes");
  Image img(static_cast<int>(w), static_cast<int>(h), 3);
  const auto* s = reinterpret_cast<const std::uint8_t*>(px.data());
  std::uint8_t* d = img.data.data();
  const bool rgb = cs == code(ColorSpace::RGB);
  if ((rgb || cs == code(ColorSpace::BGR)) && layers == 3) {
    for (std::size_t k = 0; k < n; ++k) {
      d[3 * k + 0] = s[3 * k + (rgb ? 0 : 2)];
      d[3 * k + 1] = s[3 * k + 1];
      d[3 * k + 2] = s[3 * k + (rgb ? 2 : 0)];
    }
  } else if (cs == code(ColorSpace::YUV422) && layers == 2) {
    if (w % 2 != 0) throw ProtocolError("YUV422 image of odd width " + std::to_string(w));
    for (std::size_t k = 0; k < n; k += 2) {  // Y0 U Y1 V per pixel pair (YUYV)
      const double u = s[2 * k + 1] - 128.0, vv = s[2 * k + 3] - 128.0;
      for (int j = 0; j < 2; ++j) {
        const double y = s[2 * k + 2 * j];
        d[3 * (k + j) + 0] = clamp_byte(y + 1.402 * vv);
        d[3 * (k + j) + 1] = clamp_byte(y - 0.344136 * u - 0.714136 * vv);
        d[3 * (k + j) + 2] = clamp_byte(y + 1.772 * u);
      }
    }
  } else if (cs == code(ColorSpace::Y) && layers == 1) {
    for (std::size_t k = 0; k < n; ++k) d[3 * k] = d[3 * k + 1] = d[3 * k + 2] = s[k];
  } else {
    throw ProtocolError("ALImage colour space " + std::to_string(cs) + " with " + std::to_string(layers) +
                        " layers is not supported (RGB 11, BGR 13, YUV422 9, Y 0)");
  }
  return img;
}

std::string pack_image(const Image& rgb, ColorSpace cs, int& layers) {
  rgb.validate("pack_image");
  if (rgb.channels != 3) throw std::invalid_argument("pack_image: expected an RGB image");
  const std::size_t n = static_cast<std::size_t>(rgb.width) * rgb.height;
  const std::uint8_t* s = rgb.data.data();
  std::string out;
  if (cs == ColorSpace::RGB || cs == ColorSpace::BGR) {
    const bool same = cs == ColorSpace::RGB;
    layers = 3;
    out.resize(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      out[3 * k + 0] = static_cast<char>(s[3 * k + (same ? 0 : 2)]);
      out[3 * k + 1] = static_cast<char>(s[3 * k + 1]);
      out[3 * k + 2] = static_cast<char>(s[3 * k + (same ? 2 : 0)]);
    }
    return out;
  }
  auto luma = [&](std::size_t k) { return 0.299 * s[3 * k] + 0.587 * s[3 * k + 1] + 0.114 * s[3 * k + 2]; };
  if (cs == ColorSpace::Y) {
    layers = 1;
    out.resize(n);
    for (std::size_t k = 0; k < n; ++k) out[k] = static_cast<char>(clamp_byte(luma(k)));
    return out;
  }
  if (cs == ColorSpace::YUV422) {
    if (rgb.width % 2 != 0) throw std::invalid_argument("pack_image: YUV422 needs an even width");
    layers = 2;
    out.resize(2 * n);
    for (std::size_t k = 0; k < n; k += 2) {
      double b = (s[3 * k + 2] + s[3 * k + 5]) / 2.0, r = (s[3 * k] + s[3 * k + 3]) / 2.0;
      double y0 = luma(k), y1 = luma(k + 1), ya = (y0 + y1) / 2.0;
      out[2 * k + 0] = static_cast<char>(clamp_byte(y0));
      out[2 * k + 1] = static_cast<char>(clamp_byte(128.0 + (b - ya) / 1.772));
      out[2 * k + 2] = static_cast<char>(clamp_byte(y1));
      out[2 * k + 3] = static_cast<char>(clamp_byte(128.0 + (r - ya) / 1.402));
    }
    return out;
  }
  throw std::invalid_argument("pack_image: colour space must be 0, 9, 11 or 13, got " +
                              std::to_string(static_cast<int>(cs)));
}

}  // namespace anv1::nao
