#include "render/plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "render/image.h"

namespace thrustspace::render {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

// Width and height from the PNG's IHDR chunk.
std::pair<uint32_t, uint32_t> PngSize(const std::string& png) {
  const auto word = [&](std::size_t at) {
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(png[at + k]);
    return v;
  };
  return {word(16), word(20)};
}

bool IsPng(const std::string& bytes) {
  return bytes.size() > 24 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 &&
         bytes.compare(12, 4, "IHDR") == 0;
}

LineFigure Sine(int points) {
  Series s{"sin", {}, {}, false};
  for (int i = 0; i < points; ++i) {
    s.x.push_back(i * 0.01);
    s.y.push_back(std::sin(i * 0.01));
  }
  return LineFigure{
      "a title",
      "time [s]",
      {Panel{"y [m]", {s}, std::nullopt, {0.5}}, Panel{"z [m]", {s}, std::pair{-2.0, 2.0}, {}}}};
}

TEST(Plot, LinePlotIsADeterministicPngOfTheAskedSize) {
  const LineFigure figure = Sine(40000);  // long series: the per-pixel min/max reduction
  const std::string a = line_plot_png(figure);
  ASSERT_TRUE(IsPng(a));
  EXPECT_EQ(PngSize(a), (std::pair<uint32_t, uint32_t>{1100, 70 + 250 * 2 + 30}));
  EXPECT_EQ(a, line_plot_png(figure));  // same bytes
  LineFigure other = figure;
  other.panels[0].series[0].y[100] += 1.0;
  EXPECT_NE(a, line_plot_png(other));  // the data reaches the image
}

// What a reader sees of a title: inside the canvas (no dark pixel in the outer 4 columns of the
// title band) and drawn (dark pixels in the band). Fails on a title that runs past the edges.
void ExpectTitleInside(const std::string& png) {
  const Image image = image_from_png(png);
  int dark_edge = 0, dark = 0;
  for (int y = 0; y < 44; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      if (p[0] > 120 || p[1] > 120 || p[2] > 120) continue;
      ++dark;
      if (x < 4 || x >= image.width - 4) ++dark_edge;
    }
  }
  EXPECT_GT(dark, 100);
  EXPECT_EQ(dark_edge, 0);
}

TEST(Plot, LongTitlesStayInsideTheCanvas) {
  LineFigure figure = Sine(100);
  figure.width_px = 600;
  for (const char* title :
       {"Attainable torque set after the worst double failure {3,7} - ghobadi2020-config3: volume "
        "0.1234, inscribed radius 0.0456 N·m",
        "A much longer title than any figure of the report has, to be shrunk and then wrapped "
        "onto a second line because no single line at the smallest size fits a 600 px canvas",
        "Averyveryveryveryveryveryveryveryveryveryveryveryveryveryveryveryveryveryveryveryvery"
        "veryveryveryveryveryveryveryveryveryveryveryverylongwordwithoutanyspaceatall"}) {
    SCOPED_TRACE(title);
    figure.title = title;
    ExpectTitleInside(line_plot_png(figure));
  }
}

// The number of separate runs of the first palette colour (0, 114, 178) along row y: the bars of
// the first series that reach that row.
int BarRuns(const Image& image, int y) {
  int runs = 0;
  bool inside = false;
  for (int x = 0; x < image.width; ++x) {
    const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
    const bool bar = std::abs(p[0] - 0) < 8 && std::abs(p[1] - 114) < 8 && std::abs(p[2] - 178) < 8;
    runs += bar && !inside;
    inside = bar;
  }
  return runs;
}

// What a reader sees of a bar chart (issue 19): every bin drawn (19 bins, the tallest last, where
// the old legend sat), the legend in its own band (the plot area is the same with and without
// it), whole numbers labelled in full.
TEST(Plot, BarChartDrawsEveryBinWithTheLegendClearOfTheBars) {
  BarFigure bars{"active states",
                 "failures",
                 "states",
                 {},
                 {BarSeries{"subsets", {}}, BarSeries{"active", {}}}};
  for (int k = 0; k <= 18; ++k) {
    bars.categories.push_back(std::to_string(k));
    bars.series[0].values.push_back(1000.0 * (k + 1) * (k + 1));  // 1000 .. 361000
    bars.series[1].values.push_back(k < 12 ? 500.0 * k : 0.0);
  }
  const Image with = image_from_png(bar_chart_png(bars));
  EXPECT_EQ(BarRuns(with, with.height - 64 - 1), 19);  // just above the frame's bottom
  BarFigure unnamed = bars;
  for (BarSeries& s : unnamed.series) s.name.clear();
  const Image without = image_from_png(bar_chart_png(unnamed));
  ASSERT_EQ(with.rgb.size(), without.rgb.size());
  const std::size_t plot_start = 3 * static_cast<std::size_t>(with.width) * 70;  // the frame's top
  EXPECT_TRUE(
      std::equal(with.rgb.begin() + plot_start, with.rgb.end(), without.rgb.begin() + plot_start));
  // The tallest bar's label stays inside the frame: without a legend, the rows just above the
  // frame are blank.
  int dark_above = 0;
  for (int y = 62; y < 69; ++y) {
    for (int x = 0; x < with.width; ++x) {
      const uint8_t* p = &without.rgb[3 * (static_cast<std::size_t>(y) * with.width + x)];
      dark_above += p[0] < 120 && p[1] < 120 && p[2] < 120;
    }
  }
  EXPECT_EQ(dark_above, 0);  // no label pokes out of the frame into the legend band
}

// A panel without data says why in words (optimize's "no feasible layout" was a dot at (0, 0)).
TEST(Plot, PanelNoteIsWrittenInsteadOfData) {
  LineFigure figure{"front", "thrust [N]", {Panel{"1 - R", {}, std::nullopt, {}}}};
  const Image blank = image_from_png(line_plot_png(figure));
  figure.panels[0].note = "no feasible layout";
  const Image noted = image_from_png(line_plot_png(figure));
  int changed = 0;
  for (std::size_t i = 0; i < blank.rgb.size(); ++i) changed += blank.rgb[i] != noted.rgb[i];
  EXPECT_GT(changed, 100);
}

// The rows the first palette colour (0, 114, 178) reaches, as a share of the image height.
double VerticalExtent(const Image& image) {
  int top = image.height, bottom = -1;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      if (p[0] < 8 && std::abs(p[1] - 114) < 8 && std::abs(p[2] - 178) < 8) {
        top = std::min(top, y);
        bottom = std::max(bottom, y);
      }
    }
  }
  return bottom < top ? 0.0 : static_cast<double>(bottom - top) / image.height;
}

// A log axis spreads a quantity over its decades (1 - R(t) from 1e-9 to 1e-3 was a flat line
// against 0 on a linear axis).
TEST(Plot, LogAxisSpreadsDecades) {
  Series s{"", {}, {}, false};
  for (int i = 1; i <= 100; ++i) {
    s.x.push_back(i);
    s.y.push_back(1e-9 * std::pow(1e6, i / 100.0));
  }
  Series big{"", {0.0, 100.0}, {0.02, 0.04}, true};
  LineFigure figure{"unreliability", "t", {Panel{"1 - R", {s, big}, std::nullopt, {}}}};
  EXPECT_LT(VerticalExtent(image_from_png(line_plot_png(figure))), 0.1);
  figure.panels[0].log_y = true;
  EXPECT_GT(VerticalExtent(image_from_png(line_plot_png(figure))), 0.45);
}

// The legend goes where the data is not: every data pixel of the figure without a legend is still
// a data pixel with it.
TEST(Plot, LegendCoversNoData) {
  Series s{"data", {}, {}, false};
  for (int i = 0; i <= 100; ++i) {  // along the bottom, then up near the right-hand side
    s.x.push_back(i < 80 ? i * 95.0 / 80.0 : 95.0);
    s.y.push_back(i < 80 ? 0.0 : (i - 80) / 20.0);
  }
  s.x.push_back(100.0);
  s.y.push_back(0.0);
  LineFigure named{"legend", "x", {Panel{"y", {s}, std::nullopt, {}}}};
  LineFigure unnamed = named;
  unnamed.panels[0].series[0].name.clear();
  const Image with = image_from_png(line_plot_png(named));
  const Image without = image_from_png(line_plot_png(unnamed));
  int hidden = 0, data = 0;
  for (std::size_t i = 0; i + 2 < without.rgb.size(); i += 3) {
    const auto is_data = [&](const Image& image) {
      return image.rgb[i] < 8 && std::abs(image.rgb[i + 1] - 114) < 8 &&
             std::abs(image.rgb[i + 2] - 178) < 8;
    };
    data += is_data(without);
    hidden += is_data(without) && !is_data(with);
  }
  EXPECT_GT(data, 500);
  EXPECT_EQ(hidden, 0);
}

// Every row of a firing raster is seen on white: a 10 ms pulse of each of 14 rows (every palette
// colour twice) has a contrast ratio of at least 2.2:1 against the background (WCAG luminance;
// the palette's yellow had 1.3:1).
TEST(Plot, RasterRowsContrastWithWhite) {
  RasterFigure raster{"firings", "time [s]", 0.0, 1.0, {}};
  for (int r = 0; r < 14; ++r) {
    raster.rows.push_back(RasterRow{std::to_string(r + 1), {{0.5, 0.51}}});
  }
  const Image image = image_from_png(raster_png(raster));
  const auto linear = [](int c) {
    const double v = c / 255.0;
    return v <= 0.03928 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  };
  double worst = HUGE_VAL;
  int rows_seen = 0;
  for (int r = 0; r < 14; ++r) {
    const int y = 44 + 28 * r + 14;  // the middle of row r (44 px above, 28 px per row)
    double darkest = HUGE_VAL;
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      if (p[0] == p[1] && p[1] == p[2] && p[0] != 0) continue;  // grid, frame, text: greys
      const double l = 0.2126 * linear(p[0]) + 0.7152 * linear(p[1]) + 0.0722 * linear(p[2]);
      darkest = std::min(darkest, l);
    }
    if (darkest == HUGE_VAL) continue;
    ++rows_seen;
    worst = std::min(worst, 1.05 / (darkest + 0.05));
  }
  EXPECT_EQ(rows_seen, 14);
  EXPECT_GE(worst, 2.2);
}

TEST(Plot, RasterAndBarChart) {
  RasterFigure raster{"firings",
                      "time [s]",
                      0.0,
                      10.0,
                      {RasterRow{"1", {{0.0, 1.0}, {2.0, 2.01}}}, RasterRow{"2", {}}}};
  const std::string r = raster_png(raster);
  ASSERT_TRUE(IsPng(r));
  EXPECT_EQ(PngSize(r).second, 44u + 28 * 2 + 60);
  BarFigure bars{"active states",
                 "failures",
                 "states",
                 {"0", "1", "2"},
                 {BarSeries{"config 3", {1, 8, 28}}, BarSeries{"config 2", {1, 8, 16}}}};
  const std::string b = bar_chart_png(bars);
  ASSERT_TRUE(IsPng(b));
  EXPECT_EQ(PngSize(b), (std::pair<uint32_t, uint32_t>{900, 560}));
}

TEST(Plot, InconsistentDataIsRefused) {
  LineFigure bad = Sine(10);
  bad.panels[0].series[0].y.pop_back();
  EXPECT_THAT([&] { line_plot_png(bad); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("x and y lengths differ")));
  LineFigure nan = Sine(10);
  nan.panels[1].series[0].y[3] = std::nan("");
  EXPECT_THAT([&] { line_plot_png(nan); },
              ThrowsMessage<std::invalid_argument>(HasSubstr("not finite")));
  EXPECT_THROW(line_plot_png(LineFigure{}), std::invalid_argument);
  EXPECT_THROW(raster_png(RasterFigure{"", "", 1.0, 1.0, {RasterRow{"1", {}}}}),
               std::invalid_argument);
  EXPECT_THROW(bar_chart_png(BarFigure{"", "", "", {"a"}, {BarSeries{"s", {1, 2}}}}),
               std::invalid_argument);
}

TEST(Plot, NiceTicks) {
  EXPECT_THAT(nice_ticks(0.0, 400.0), ElementsAre(0, 100, 200, 300, 400));
  EXPECT_THAT(nice_ticks(-0.13, 0.27, 4), ElementsAre(-0.1, 0.0, 0.1, 0.2));
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
}

}  // namespace
}  // namespace thrustspace::render
