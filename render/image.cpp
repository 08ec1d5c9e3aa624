#include "render/image.h"

#include <cairo.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace thrustspace::render {
namespace {

struct Reader {
  const std::string* bytes;
  std::size_t at = 0;
};

cairo_status_t ReadBytes(void* closure, unsigned char* data, unsigned int length) {
  Reader* r = static_cast<Reader*>(closure);
  if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
  std::memcpy(data, r->bytes->data() + r->at, length);
  r->at += length;
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Image image_from_png(const std::string& bytes) {
  Reader reader{&bytes};
  cairo_surface_t* surface = cairo_image_surface_create_from_png_stream(&ReadBytes, &reader);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw std::invalid_argument("not a readable PNG");
  }
  cairo_surface_flush(surface);
  Image image;
  image.width = cairo_image_surface_get_width(surface);
  image.height = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  image.rgb.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const uint32_t* row =
        reinterpret_cast<const uint32_t*>(data + static_cast<std::size_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      uint8_t* out = &image.rgb[(static_cast<std::size_t>(y) * image.width + x) * 3];
      out[0] = (row[x] >> 16) & 0xff;
      out[1] = (row[x] >> 8) & 0xff;
      out[2] = row[x] & 0xff;
    }
  }
  cairo_surface_destroy(surface);
  return image;
}

ImageDifference image_difference(const Image& a, const Image& b, int threshold) {
  ImageDifference d;
  d.same_size = a.width == b.width && a.height == b.height && a.rgb.size() == b.rgb.size();
  if (!d.same_size || a.rgb.empty()) return d;
  long long sum = 0, over = 0;
  for (std::size_t p = 0; p < a.rgb.size(); p += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int diff = std::abs(int(a.rgb[p + c]) - int(b.rgb[p + c]));
      sum += diff;
      worst = std::max(worst, diff);
    }
    d.max_abs = std::max(d.max_abs, worst);
    over += worst > threshold;
  }
  d.mean_abs = static_cast<double>(sum) / a.rgb.size();
  d.fraction_over = static_cast<double>(over) / (a.rgb.size() / 3);
  return d;
}

}  // namespace thrustspace::render
