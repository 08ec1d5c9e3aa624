#pragma once

// cairo helpers shared by the 2-D plots and the text overlay of the 3-D figures: an RGB canvas,
// text anchored and aligned, PNG bytes. Implementation-only (cairo stays inside render/).
#include <cairo.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace thrustspace::render::internal {

constexpr const char* kFont = "DejaVu Sans";
constexpr double kTitleSize = 17.0;
constexpr double kLabelSize = 14.0;
constexpr double kTickSize = 12.0;

struct Rgb {
  double r, g, b;
};

// Colour-blind-safe palette (Okabe-Ito), then greys.
inline const Rgb kPalette[] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                               {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                               {0.941, 0.894, 0.259}, {0.000, 0.000, 0.000}};

inline Rgb PaletteColour(std::size_t k) {
  return kPalette[k % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

struct Canvas {
  Surface surface;
  Context cr;
  Canvas(int width, int height)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height),
                &cairo_surface_destroy),
        cr(cairo_create(surface.get()), &cairo_destroy) {
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      throw std::runtime_error("cairo could not create a " + std::to_string(width) + " x " +
                               std::to_string(height) + " image");
    }
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
  }
  cairo_t* operator*() const { return cr.get(); }
};

inline cairo_status_t AppendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

inline std::string Png(const Canvas& canvas) {
  std::string bytes;
  cairo_surface_flush(canvas.surface.get());
  if (cairo_surface_write_to_png_stream(canvas.surface.get(), &AppendBytes, &bytes) !=
      CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cairo could not encode the PNG");
  }
  return bytes;
}

enum class Align { kLeft, kCentre, kRight };

// Text with its anchor at (x, y): horizontally by `align`, vertically centred.
inline void Text(cairo_t* cr, const std::string& text, double x, double y, double size, Align align,
                 bool bold = false, double angle = 0.0) {
  cairo_save(cr);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, angle);
  const double dx = align == Align::kLeft     ? 0.0
                    : align == Align::kCentre ? -e.x_advance / 2
                                              : -e.x_advance;
  cairo_move_to(cr, dx, size * 0.36);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_show_text(cr, text.c_str());
  cairo_restore(cr);
}

inline double TextWidth(cairo_t* cr, const std::string& text, double size) {
  cairo_save(cr);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_restore(cr);
  return e.x_advance;
}

}  // namespace thrustspace::render::internal
