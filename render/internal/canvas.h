#pragma once

// cairo helpers shared by the 2-D plots and the text overlay of the 3-D figures: an RGB canvas,
// text anchored and aligned, PNG bytes. Implementation-only (cairo stays inside render/).
#include <cairo.h>

#include <algorithm>
#include <cmath>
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

// Colour-blind-safe palette (Okabe-Ito) without its yellow, which a thin line or a 10 ms pulse on
// white does not show (contrast 1.3:1; every colour here is at least 2.2:1), then black.
inline const Rgb kPalette[] = {{0.000, 0.447, 0.698}, {0.835, 0.369, 0.000}, {0.000, 0.620, 0.451},
                               {0.800, 0.475, 0.655}, {0.902, 0.624, 0.000}, {0.337, 0.706, 0.914},
                               {0.000, 0.000, 0.000}};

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

inline double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold = false) {
  cairo_save(cr);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, text.c_str(), &e);
  cairo_restore(cr);
  return e.x_advance;
}

inline double BoldTextWidth(cairo_t* cr, const std::string& text, double size) {
  return TextWidth(cr, text, size, true);
}

// A figure's title centred in the band above y = 2 * `centre_y`, never past the canvas edges:
// at kTitleSize when it fits within `width` less 12 px margins, else shrunk (down to 12 px), else
// wrapped at a word into two lines at 13 px (the second line breaks, ending in "...", only if a
// single word is wider than the canvas).
inline void Title(cairo_t* cr, const std::string& text, double width, double centre_y) {
  const double room = width - 24.0;
  const double full = BoldTextWidth(cr, text, kTitleSize);
  if (full <= room) {
    Text(cr, text, width / 2.0, centre_y, kTitleSize, Align::kCentre, true);
    return;
  }
  const double shrunk = kTitleSize * room / full;
  if (shrunk >= 12.0) {
    Text(cr, text, width / 2.0, centre_y, shrunk, Align::kCentre, true);
    return;
  }
  // Two lines: the split at a space that makes the longer line shortest.
  const double size = 13.0;
  std::size_t best = std::string::npos;
  double best_width = HUGE_VAL;
  for (std::size_t k = text.find(' '); k != std::string::npos; k = text.find(' ', k + 1)) {
    const double w = std::max(BoldTextWidth(cr, text.substr(0, k), size),
                              BoldTextWidth(cr, text.substr(k + 1), size));
    if (w < best_width) best_width = w, best = k;
  }
  std::string first = best == std::string::npos ? text : text.substr(0, best);
  std::string second = best == std::string::npos ? "" : text.substr(best + 1);
  // A line still too wide loses its end to an ellipsis.
  for (std::string* line : {&first, &second}) {
    if (BoldTextWidth(cr, *line, size) <= room) continue;
    while (!line->empty() && BoldTextWidth(cr, *line + "...", size) > room) {
      // One character off the end (its UTF-8 continuation bytes, then its lead byte).
      while (!line->empty() && (static_cast<unsigned char>(line->back()) & 0xC0) == 0x80) {
        line->pop_back();
      }
      if (!line->empty()) line->pop_back();
    }
    *line += "...";
  }
  Text(cr, first, width / 2.0, centre_y - 8.0, size, Align::kCentre, true);
  if (!second.empty()) Text(cr, second, width / 2.0, centre_y + 8.0, size, Align::kCentre, true);
}

}  // namespace thrustspace::render::internal
