// Test helper: decodes a PNG (bytes or file) with cairo into an RGB pixel grid, so tests can
// check where things landed in a plot or a browser screenshot.
#pragma once

#include <cairo.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace png_test {

struct Pixel {
  int r = 0, g = 0, b = 0;
};

struct Image {
  int width = 0, height = 0;
  std::vector<Pixel> px;  // row-major
  Pixel at(int x, int y) const { return px.at(static_cast<std::size_t>(y) * width + x); }
};

inline Image decode_png(const std::string& bytes) {
  struct Reader {
    const std::string* s;
    std::size_t pos = 0;
  } rd{&bytes};
  auto read = [](void* closure, unsigned char* data, unsigned int n) -> cairo_status_t {
    auto* r = static_cast<Reader*>(closure);
    if (r->pos + n > r->s->size()) return CAIRO_STATUS_READ_ERROR;
    r->s->copy(reinterpret_cast<char*>(data), n, r->pos);
    r->pos += n;
    return CAIRO_STATUS_SUCCESS;
  };
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> s(
      cairo_image_surface_create_from_png_stream(read, &rd), &cairo_surface_destroy);
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(std::string("PNG decode: ") +
                             cairo_status_to_string(cairo_surface_status(s.get())));
  const cairo_format_t f = cairo_image_surface_get_format(s.get());
  if (f != CAIRO_FORMAT_RGB24 && f != CAIRO_FORMAT_ARGB32)
    throw std::runtime_error("PNG decode: unexpected pixel format");
  Image im;
  im.width = cairo_image_surface_get_width(s.get());
  im.height = cairo_image_surface_get_height(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  const unsigned char* data = cairo_image_surface_get_data(s.get());
  im.px.resize(static_cast<std::size_t>(im.width) * im.height);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x) {
      // cairo's pixels are native-endian 32-bit 0xAARRGGBB (premultiplied alpha for ARGB32;
      // screenshots and our plots are opaque, so that is the colour itself).
      std::uint32_t v;
      std::memcpy(&v, data + static_cast<std::size_t>(y) * stride + 4 * x, 4);
      im.px[static_cast<std::size_t>(y) * im.width + x] = {static_cast<int>((v >> 16) & 0xff),
                                                           static_cast<int>((v >> 8) & 0xff),
                                                           static_cast<int>(v & 0xff)};
    }
  return im;
}

inline Image read_png(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return decode_png(os.str());
}

}  // namespace png_test
