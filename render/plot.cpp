// cairo 2-D plots. Text uses cairo's font selection (fontconfig) with "DejaVu Sans", which the
// README's install line provides (fonts-dejavu-core); output is deterministic for a given font.
#include "render/plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "render/internal/canvas.h"

namespace thrustspace::render {
namespace {

using namespace internal;  // NOLINT: the canvas helpers of this module

std::string TickLabel(double value, double step) {
  if (std::abs(value) < step * 1e-9) value = 0.0;
  const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  char buffer[64];
  if (std::abs(value) >= 1e5 || (value != 0.0 && std::abs(value) < 1e-4)) {
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*f", std::min(decimals, 9), value);
  }
  return buffer;
}

struct Box {
  double left, top, width, height;
  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

struct Scale {
  double lo, hi;     // data range
  double a, b;       // pixel range (a at lo)
  bool log = false;  // lo > 0: decades; values <= lo map to a
  double operator()(double v) const {
    if (log) {
      const double t =
          (std::log10(std::max(v, lo)) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
      return a + t * (b - a);
    }
    return a + (v - lo) / (hi - lo) * (b - a);
  }
};

std::pair<double, double> Padded(double lo, double hi) {
  if (!(lo < hi)) {
    const double half = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    return {lo - half, hi + half};
  }
  const double pad = 0.05 * (hi - lo);
  return {lo - pad, hi + pad};
}

void CheckFinite(double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(what) + " is not finite");
}

// Vertical grid lines at the x ticks, labelled below the box when asked.
void XGrid(cairo_t* cr, const Box& box, const Scale& xs, bool labels) {
  cairo_set_line_width(cr, 1.0);
  const std::vector<double> ticks = nice_ticks(xs.lo, xs.hi);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const double px = std::round(xs(t)) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px, box.top);
    cairo_line_to(cr, px, box.bottom());
    cairo_stroke(cr);
    if (labels) Text(cr, TickLabel(t, step), px, box.bottom() + 14, kTickSize, Align::kCentre);
  }
}

// Horizontal grid lines at the y ticks, labelled left of the box.
void YGrid(cairo_t* cr, const Box& box, const Scale& ys) {
  cairo_set_line_width(cr, 1.0);
  if (ys.log) {  // a line and a label at every decade
    for (int e = static_cast<int>(std::ceil(std::log10(ys.lo) - 1e-9));
         e <= static_cast<int>(std::floor(std::log10(ys.hi) + 1e-9)); ++e) {
      const double py = std::round(ys(std::pow(10.0, e))) + 0.5;
      cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
      cairo_move_to(cr, box.left, py);
      cairo_line_to(cr, box.right(), py);
      cairo_stroke(cr);
      char label[16];
      std::snprintf(label, sizeof label, "1e%d", e);
      Text(cr, e == 0 ? "1" : label, box.left - 6, py, kTickSize, Align::kRight);
    }
    return;
  }
  const std::vector<double> ticks = nice_ticks(ys.lo, ys.hi, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const double py = std::round(ys(t)) + 0.5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, box.left, py);
    cairo_line_to(cr, box.right(), py);
    cairo_stroke(cr);
    Text(cr, TickLabel(t, step), box.left - 6, py, kTickSize, Align::kRight);
  }
}

void Frame(cairo_t* cr, const Box& box) {
  cairo_set_line_width(cr, 1.0);
  cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
  cairo_rectangle(cr, std::round(box.left) + 0.5, std::round(box.top) + 0.5, std::round(box.width),
                  std::round(box.height));
  cairo_stroke(cr);
}

// Axes frame, grid, ticks and their labels.
void Axes(cairo_t* cr, const Box& box, const Scale& xs, const Scale& ys, bool x_labels) {
  XGrid(cr, box, xs, x_labels);
  YGrid(cr, box, ys);
  Frame(cr, box);
}

// The legend in the corner of the box that covers the fewest of `data` (pixel positions of the
// plotted points; top right on a tie), so that it does not hide what it explains.
void Legend(cairo_t* cr, const Box& box, const std::vector<std::pair<std::string, Rgb>>& entries,
            const std::vector<bool>& dashed, const std::vector<bool>& markers = {},
            const std::vector<std::pair<double, double>>& data = {}) {
  if (entries.empty()) return;
  double width = 0.0;
  for (const auto& [name, unused] : entries)
    width = std::max(width, TextWidth(cr, name, kTickSize));
  const double row = 18.0;
  const double w = width + 44.0;
  const double h = row * entries.size() + 8.0;
  double x = box.right() - w - 8.0;
  double y = box.top + 8.0;
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  for (const auto& [cx, cy] :
       {std::pair{box.right() - w - 8.0, box.top + 8.0}, std::pair{box.left + 8.0, box.top + 8.0},
        std::pair{box.right() - w - 8.0, box.bottom() - h - 8.0},
        std::pair{box.left + 8.0, box.bottom() - h - 8.0}}) {
    std::size_t covered = 0;
    for (const auto& [px, py] : data) {
      covered += px >= cx - 4 && px <= cx + w + 4 && py >= cy - 4 && py <= cy + h + 4;
    }
    if (covered < fewest) fewest = covered, x = cx, y = cy;
  }
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_rectangle(cr, x, y, w, h);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double cy = y + 4.0 + row * (k + 0.5);
    cairo_set_source_rgb(cr, entries[k].second.r, entries[k].second.g, entries[k].second.b);
    cairo_set_line_width(cr, 2.0);
    const double dash[] = {6.0, 4.0};
    if (k < markers.size() && markers[k]) {
      cairo_arc(cr, x + 18, cy, 4.0, 0.0, 2.0 * M_PI);
      cairo_fill(cr);
    } else {
      cairo_set_dash(cr, dash, dashed[k] ? 2 : 0, 0.0);
      cairo_move_to(cr, x + 6, cy);
      cairo_line_to(cr, x + 30, cy);
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0.0);
    Text(cr, entries[k].first, x + 36, cy, kTickSize, Align::kLeft);
  }
}

// Draws a polyline; long series are reduced to their min/max per pixel column, which keeps every
// excursion visible.
void Polyline(cairo_t* cr, const Series& s, const Scale& xs, const Scale& ys) {
  const std::size_t n = s.x.size();
  if (n == 0) return;
  const double pixels = std::abs(xs.b - xs.a);
  if (n <= static_cast<std::size_t>(4 * pixels)) {
    cairo_move_to(cr, xs(s.x[0]), ys(s.y[0]));
    for (std::size_t i = 1; i < n; ++i) cairo_line_to(cr, xs(s.x[i]), ys(s.y[i]));
    if (n == 1) cairo_line_to(cr, xs(s.x[0]) + 0.5, ys(s.y[0]));
    cairo_stroke(cr);
    return;
  }
  std::size_t i = 0;
  bool first = true;
  while (i < n) {
    const double column = std::floor(xs(s.x[i]));
    double lo = s.y[i], hi = s.y[i];
    std::size_t lo_at = i, hi_at = i;
    std::size_t j = i;
    for (; j < n && std::floor(xs(s.x[j])) == column; ++j) {
      if (s.y[j] < lo) lo = s.y[j], lo_at = j;
      if (s.y[j] > hi) hi = s.y[j], hi_at = j;
    }
    const std::size_t a = std::min(lo_at, hi_at), b = std::max(lo_at, hi_at);
    const std::size_t points[] = {i, a, b, j - 1};
    for (std::size_t p : points) {
      if (first) {
        cairo_move_to(cr, xs(s.x[p]), ys(s.y[p]));
        first = false;
      } else {
        cairo_line_to(cr, xs(s.x[p]), ys(s.y[p]));
      }
    }
    i = j;
  }
  cairo_stroke(cr);
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return ticks;
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::string line_plot_png(const LineFigure& figure) {
  if (figure.panels.empty()) throw std::invalid_argument("a line figure needs at least one panel");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo;
  for (const Panel& panel : figure.panels) {
    for (const Series& s : panel.series) {
      if (s.x.size() != s.y.size()) {
        throw std::invalid_argument("series \"" + s.name + "\": x and y lengths differ");
      }
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        CheckFinite(s.x[i], "an x value");
        CheckFinite(s.y[i], "a y value");
        x_lo = std::min(x_lo, s.x[i]);
        x_hi = std::max(x_hi, s.x[i]);
      }
    }
  }
  if (!(x_lo <= x_hi)) x_lo = 0.0, x_hi = 1.0;
  bool scatter = false;
  for (const Panel& panel : figure.panels) {
    for (const Series& s : panel.series) scatter = scatter || s.markers;
  }
  if (scatter) std::tie(x_lo, x_hi) = Padded(x_lo, x_hi);  // dots stay off the frame
  if (x_lo == x_hi) x_hi = x_lo + 1.0;

  const int panels = static_cast<int>(figure.panels.size());
  const int width = figure.width_px;
  const int height = figure.height_px > 0 ? figure.height_px : 70 + 250 * panels + 30;
  Canvas canvas(width, height);
  cairo_t* cr = *canvas;
  Title(cr, figure.title, width, 22);

  const double left = 92.0, right = 24.0, top = 44.0, bottom = 56.0, gap = 18.0;
  const double panel_height = (height - top - bottom - gap * (panels - 1)) / panels;
  for (int p = 0; p < panels; ++p) {
    const Panel& panel = figure.panels[p];
    const Box box{left, top + p * (panel_height + gap), width - left - right, panel_height};
    double y_lo = std::numeric_limits<double>::infinity(), y_hi = -y_lo;
    if (panel.log_y && !panel.y_range) {
      // Whole decades around the positive values and marks.
      for (const Series& s : panel.series) {
        for (double y : s.y) {
          if (y > 0.0) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
        }
      }
      for (double m : panel.y_marks) {
        if (m > 0.0) y_lo = std::min(y_lo, m), y_hi = std::max(y_hi, m);
      }
      if (!(y_lo <= y_hi)) y_lo = 0.1, y_hi = 1.0;
      y_lo = std::pow(10.0, std::floor(std::log10(y_lo)));
      y_hi = std::pow(10.0, std::ceil(std::log10(y_hi)));
      if (y_hi <= y_lo) y_hi = 10.0 * y_lo;
    } else if (panel.y_range) {
      y_lo = panel.y_range->first;
      y_hi = panel.y_range->second;
    } else {
      for (const Series& s : panel.series) {
        for (double y : s.y) y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
      }
      for (double m : panel.y_marks) y_lo = std::min(y_lo, m), y_hi = std::max(y_hi, m);
      if (!(y_lo <= y_hi)) y_lo = 0.0, y_hi = 1.0;
      std::tie(y_lo, y_hi) = Padded(y_lo, y_hi);
    }
    const Scale xs{x_lo, x_hi, box.left, box.right()};
    const Scale ys{y_lo, y_hi, box.bottom(), box.top, panel.log_y && y_lo > 0.0};
    Axes(cr, box, xs, ys, p == panels - 1);
    Text(cr, panel.y_label, 22, box.top + box.height / 2, kLabelSize, Align::kCentre, false,
         -M_PI / 2);

    cairo_save(cr);
    cairo_rectangle(cr, box.left, box.top, box.width, box.height);
    cairo_clip(cr);
    for (double m : panel.y_marks) {
      const double dash[] = {3.0, 3.0};
      cairo_set_dash(cr, dash, 2, 0.0);
      cairo_set_source_rgb(cr, 0.45, 0.45, 0.45);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, box.left, ys(m));
      cairo_line_to(cr, box.right(), ys(m));
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0.0);
    }
    std::vector<std::pair<std::string, Rgb>> entries;
    std::vector<bool> dashed, markers;
    std::vector<std::pair<double, double>> data;  // where the points are, for the legend
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& s = panel.series[k];
      const std::size_t stride = std::max<std::size_t>(1, s.x.size() / 4000);
      for (std::size_t i = 0; i < s.x.size(); i += stride)
        data.emplace_back(xs(s.x[i]), ys(s.y[i]));
      const Rgb c = PaletteColour(k);
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_set_line_width(cr, 1.8);
      const double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0.0);
      if (s.markers) {
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          cairo_new_sub_path(cr);
          cairo_arc(cr, xs(s.x[i]), ys(s.y[i]), 4.0, 0.0, 2.0 * M_PI);
        }
        cairo_fill(cr);
      } else {
        Polyline(cr, s, xs, ys);
      }
      cairo_set_dash(cr, nullptr, 0, 0.0);
      if (!s.name.empty()) {
        entries.emplace_back(s.name, c);
        dashed.push_back(s.dashed);
        markers.push_back(s.markers);
      }
    }
    cairo_restore(cr);
    if (!panel.note.empty()) {
      Text(cr, panel.note, box.left + box.width / 2, box.top + 22, kLabelSize, Align::kCentre,
           true);
    }
    Legend(cr, box, entries, dashed, markers, data);
  }
  Text(cr, figure.x_label, left + (width - left - right) / 2, height - 18, kLabelSize,
       Align::kCentre);
  return Png(canvas);
}

std::string raster_png(const RasterFigure& figure) {
  CheckFinite(figure.x_min, "x_min");
  CheckFinite(figure.x_max, "x_max");
  if (!(figure.x_max > figure.x_min)) throw std::invalid_argument("raster x range is empty");
  if (figure.rows.empty()) throw std::invalid_argument("a raster needs at least one row");
  const int rows = static_cast<int>(figure.rows.size());
  const int width = figure.width_px;
  const int height = figure.height_px > 0 ? figure.height_px : 44 + 28 * rows + 60;
  Canvas canvas(width, height);
  cairo_t* cr = *canvas;
  Title(cr, figure.title, width, 22);
  const double left = 92.0, right = 24.0, top = 44.0, bottom = 56.0;
  const Box box{left, top, width - left - right, height - top - bottom};
  const Scale xs{figure.x_min, figure.x_max, box.left, box.right()};
  const Scale ys{-0.5, rows - 0.5, box.top, box.bottom()};
  XGrid(cr, box, xs, true);
  const double bar = std::min(18.0, box.height / rows * 0.7);
  for (int r = 0; r < rows; ++r) {
    const RasterRow& row = figure.rows[r];
    const double cy = ys(r);
    Text(cr, row.label, box.left - 8, cy, kTickSize, Align::kRight);
    const Rgb c = PaletteColour(r);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    for (const auto& [start, end] : row.on) {
      CheckFinite(start, "an interval start");
      CheckFinite(end, "an interval end");
      const double x0 = std::clamp(xs(start), box.left, box.right());
      const double x1 = std::clamp(xs(end), box.left, box.right());
      cairo_rectangle(cr, x0, cy - bar / 2, std::max(x1 - x0, 0.6), bar);
    }
    cairo_fill(cr);
  }
  Frame(cr, box);
  Text(cr, figure.x_label, left + box.width / 2, height - 18, kLabelSize, Align::kCentre);
  return Png(canvas);
}

// A bar's value as its label: whole numbers in full ("48620", never "4.862e+04"), others to four
// significant digits.
std::string BarLabel(double v) {
  char label[32];
  if (v == std::round(v) && std::abs(v) < 1e12) {
    std::snprintf(label, sizeof label, "%.0f", v);
  } else {
    std::snprintf(label, sizeof label, "%.4g", v);
  }
  return label;
}

std::string bar_chart_png(const BarFigure& figure) {
  if (figure.categories.empty()) throw std::invalid_argument("a bar chart needs categories");
  double hi = 0.0, lo = 0.0;
  for (const BarSeries& s : figure.series) {
    if (s.values.size() != figure.categories.size()) {
      throw std::invalid_argument("bar series \"" + s.name + "\": one value per category needed");
    }
    for (double v : s.values) {
      CheckFinite(v, "a bar value");
      hi = std::max(hi, v);
      lo = std::min(lo, v);
    }
  }
  if (hi == lo) hi = lo + 1.0;
  const int width = figure.width_px, height = figure.height_px;
  Canvas canvas(width, height);
  cairo_t* cr = *canvas;
  Title(cr, figure.title, width, 22);
  // The legend has its own band between the title and the frame (never over the bars), always
  // reserved so that the plot does not move with it.
  const double left = 92.0, right = 24.0, top = 70.0, bottom = 64.0;
  const Box box{left, top, width - left - right, height - top - bottom};
  const std::size_t groups = figure.categories.size();
  const std::size_t per = std::max<std::size_t>(1, figure.series.size());
  const double slot = box.width / static_cast<double>(groups) * 0.8 / static_cast<double>(per);
  // Value labels wider than their bar are drawn upright (rotated); the scale leaves room above
  // the tallest bar for the longest label either way.
  const double label_size = kTickSize * 0.9;
  double longest = 0.0;
  for (const BarSeries& s : figure.series) {
    for (double v : s.values) longest = std::max(longest, TextWidth(cr, BarLabel(v), label_size));
  }
  const bool upright = longest > slot * 1.05;
  const double headroom_px = (upright ? longest : label_size) + 14.0;
  const double top_value = lo + (hi - lo) * box.height / std::max(box.height - headroom_px, 1.0);
  const Scale xs{0.0, static_cast<double>(groups), box.left, box.right()};
  const Scale ys{lo, top_value, box.bottom(), box.top};
  YGrid(cr, box, ys);
  std::vector<std::pair<std::string, Rgb>> entries;
  for (std::size_t k = 0; k < figure.series.size(); ++k) {
    const Rgb c = PaletteColour(k);
    if (!figure.series[k].name.empty()) entries.emplace_back(figure.series[k].name, c);
    for (std::size_t g = 0; g < groups; ++g) {
      const double v = figure.series[k].values[g];
      const double x0 = xs(g + 0.1) + slot * k;
      double y0 = ys(std::max(v, 0.0));
      const double y1 = ys(std::min(v, 0.0));
      if (v != 0.0 && y1 - y0 < 2.0) y0 = y1 - 2.0;  // a non-zero bar is always seen
      cairo_set_source_rgb(cr, c.r, c.g, c.b);
      cairo_rectangle(cr, x0, y0, slot * 0.92, y1 - y0);
      cairo_fill(cr);
      const std::string label = BarLabel(v);
      if (upright) {
        Text(cr, label, x0 + slot * 0.46, y0 - 6, label_size, Align::kLeft, false, -M_PI / 2);
      } else {
        Text(cr, label, x0 + slot * 0.46, y0 - 9, label_size, Align::kCentre);
      }
    }
  }
  for (std::size_t g = 0; g < groups; ++g) {
    Text(cr, figure.categories[g], xs(g + 0.5), box.bottom() + 14, kTickSize, Align::kCentre);
  }
  Frame(cr, box);
  Text(cr, figure.y_label, 22, box.top + box.height / 2, kLabelSize, Align::kCentre, false,
       -M_PI / 2);
  Text(cr, figure.x_label, left + box.width / 2, height - 18, kLabelSize, Align::kCentre);
  // The legend's entries in one row, centred in the band above the frame.
  double row_width = 0.0;
  for (const auto& [name, unused] : entries) row_width += 30.0 + TextWidth(cr, name, kTickSize);
  double x = std::max(box.left, box.left + (box.width - row_width) / 2.0);
  const double y = top - 16.0;
  for (const auto& [name, c] : entries) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    cairo_rectangle(cr, x, y - 6, 14, 12);
    cairo_fill(cr);
    Text(cr, name, x + 19, y, kTickSize, Align::kLeft);
    x += 30.0 + TextWidth(cr, name, kTickSize);
  }
  return Png(canvas);
}

}  // namespace thrustspace::render
