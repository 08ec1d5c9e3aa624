#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace thrustspace::render {

// 2-D plots drawn with cairo into PNG bytes. Plain data in, bytes out: the caller writes the file
// (atomically). The same input gives the same bytes.

struct Series {
  std::string name;       // legend entry; empty hides it from the legend
  std::vector<double> x;  // same length as y
  std::vector<double> y;
  bool dashed = false;
  bool markers = false;  // points as dots instead of a line (a scatter plot)
};

// One axes box; a figure stacks panels vertically and they share the x axis.
struct Panel {
  std::string y_label;  // with the unit: "yaw [deg]"
  std::vector<Series> series;
  std::optional<std::pair<double, double>> y_range;  // fixed range; automatic otherwise
  std::vector<double> y_marks;                       // horizontal reference lines (bands)
  std::string note = "";  // written across the middle of the panel (e.g. why it holds no data)
  // A logarithmic y axis (decades): values <= 0 sit on the bottom edge. For quantities that span
  // decades or approach a bound (1 - R(t), an error settling into a band).
  bool log_y = false;
};

struct LineFigure {
  std::string title;
  std::string x_label;  // with the unit: "time [s]"
  std::vector<Panel> panels;
  int width_px = 1100;
  int height_px = 0;  // 0: 260 px per panel plus the title
};

// Horizontal bars: for each row, the intervals during which it is on (a thruster firing raster).
struct RasterRow {
  std::string label;
  std::vector<std::pair<double, double>> on;  // [start, end) in x units
};

struct RasterFigure {
  std::string title;
  std::string x_label;
  double x_min = 0.0;
  double x_max = 1.0;
  std::vector<RasterRow> rows;
  int width_px = 1100;
  int height_px = 0;  // 0: 28 px per row plus margins
};

// Grouped bars: one group per category, one bar per series.
struct BarSeries {
  std::string name;
  std::vector<double> values;  // one per category
};

struct BarFigure {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  int width_px = 900;
  int height_px = 560;
};

// PNG bytes. Throws std::invalid_argument for inconsistent data (x and y lengths differ,
// non-finite values, no panels).
std::string line_plot_png(const LineFigure& figure);
std::string raster_png(const RasterFigure& figure);
std::string bar_chart_png(const BarFigure& figure);

// Tick positions for [lo, hi]: 1-2-5 steps, about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace thrustspace::render
