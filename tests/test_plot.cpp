// PNG charts (src/viz): tick placement, the palette, and the rendered images
// of line charts, bar charts and stick-figure strips, decoded with cairo and
// checked pixel by pixel; the errors of bad input; the atomic writers.
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "base/error.h"
#include "base/file_io.h"
#include "motion/vec.h"
#include "test_support.h"
#include "test_support_png.h"
#include "viz/axes.h"
#include "viz/bar_chart.h"
#include "viz/figure_strip.h"
#include "viz/line_chart.h"
#include "viz/style.h"

namespace viz = troupe::viz;
using troupe::base::Error;
using troupe::base::Rgb;
using troupe::motion::Vec3;
using troupe::test::decode;
using troupe::test::Image;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const std::string kPngSignature("\x89PNG\r\n\x1a\n", 8);

// ---------------------------------------------------------------- cairo's caches

// Freed after the tests so LeakSanitizer reports only real leaks.
[[maybe_unused]] testing::Environment* const kFreeCairoCaches =
    testing::AddGlobalTestEnvironment(new troupe::test::FreeCairoCaches);

// ---------------------------------------------------------------- decoding

// Colour within `tol` per channel: antialiased edges blend with the background,
// so only pixels (nearly) fully covered by a stroke or fill count.
bool near(Rgb a, Rgb b, int tol = 6) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}

constexpr Rgb kWhite{0xFF, 0xFF, 0xFF};
// The ground line (0xC8 grey, antialiased onto white): a light neutral grey.
bool is_ground(Rgb p) { return p.r == p.g && p.g == p.b && p.r >= 0xC0 && p.r <= 0xF0; }

// Pixels matching `pred` in columns [x0, x1) (all rows).
struct Found {
  long count = 0;
  int min_x = std::numeric_limits<int>::max(), max_x = -1, min_y = std::numeric_limits<int>::max(), max_y = -1;
  double sum_x = 0;
  double mean_x() const { return count > 0 ? sum_x / static_cast<double>(count) : kNaN; }
  int w() const { return max_x - min_x + 1; }
  int h() const { return max_y - min_y + 1; }
};

Found scan(const Image& img, const std::function<bool(Rgb)>& pred, int x0 = 0, int x1 = -1) {
  if (x1 < 0) x1 = img.width;
  Found f;
  for (int y = 0; y < img.height; ++y)
    for (int x = x0; x < x1; ++x)
      if (pred(img.at(x, y))) {
        ++f.count;
        f.sum_x += x;
        f.min_x = std::min(f.min_x, x), f.max_x = std::max(f.max_x, x);
        f.min_y = std::min(f.min_y, y), f.max_y = std::max(f.max_y, y);
      }
  return f;
}

Found find_colour(const Image& img, Rgb c, int x0 = 0, int x1 = -1) {
  return scan(
      img, [c](Rgb p) { return near(p, c); }, x0, x1);
}

long non_white(const Image& img) {
  return scan(img, [](Rgb p) { return !(p == kWhite); }).count;
}

// Whether column x holds a pixel of colour c.
bool column_has(const Image& img, int x, Rgb c) {
  for (int y = 0; y < img.height; ++y)
    if (near(img.at(x, y), c)) return true;
  return false;
}

// The longest horizontal run of pixels of colour c in any row.
int longest_row_run(const Image& img, Rgb c) {
  int best = 0;
  for (int y = 0; y < img.height; ++y) {
    int run = 0;
    for (int x = 0; x < img.width; ++x) {
      run = near(img.at(x, y), c) ? run + 1 : 0;
      best = std::max(best, run);
    }
  }
  return best;
}

// Maximal runs of adjacent columns that hold colour c: [first, last] pairs.
std::vector<std::pair<int, int>> column_runs(const Image& img, Rgb c) {
  std::vector<std::pair<int, int>> runs;
  int start = -1;
  for (int x = 0; x <= img.width; ++x) {
    const bool has = x < img.width && column_has(img, x, c);
    if (has && start < 0) start = x;
    if (!has && start >= 0) runs.emplace_back(start, x - 1), start = -1;
  }
  return runs;
}

// Checks PNG bytes: signature, decodable, the given size, not blank. Returns the image.
Image expect_png(const std::string& png, int width, int height) {
  EXPECT_GE(png.size(), kPngSignature.size());
  EXPECT_EQ(png.substr(0, kPngSignature.size()), kPngSignature);
  Image img = decode(png);
  EXPECT_EQ(img.width, width);
  EXPECT_EQ(img.height, height);
  EXPECT_GT(non_white(img), 0) << "blank image";
  return img;
}

// Runs f, expecting base::Error whose message contains every one of `parts`.
template <typename F>
void expect_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
    ADD_FAILURE() << "no troupe::base::Error thrown (expected one containing '" << *parts.begin() << "')";
  } catch (const troupe::base::Error& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

// ---------------------------------------------------------------- sample charts

viz::Series ramp(std::string name, int n, double slope, double offset = 0) {
  viz::Series s;
  s.name = std::move(name);
  for (int i = 0; i < n; ++i) {
    s.x.push_back(i);
    s.y.push_back(offset + slope * i);
  }
  return s;
}

viz::LineChart two_lines() {
  viz::LineChart c;
  c.title = "Error per frame";
  c.x_label = "frame";
  c.y_label = "error (cm)";
  c.series = {ramp("", 11, 1.0), ramp("", 11, -0.5, 10)};
  return c;
}

viz::BarChart bars() {
  viz::BarChart c;
  c.title = "Mean error";
  c.y_label = "cm";
  c.categories = {"walk", "run", "jump"};
  c.series = {{"", {1, 2, 3}}};
  return c;
}

// A symmetric stick figure standing on y = 0, its root (pelvis) at (cx, 100 * scale, cz).
viz::StickFigure person(double cx = 0, double scale = 1, double cz = 0) {
  viz::StickFigure f;
  const std::vector<Vec3> j = {{0, 100, 0},  {0, 150, 0}, {0, 170, 0}, {-30, 120, 0},
                               {30, 120, 0}, {-15, 0, 0}, {15, 0, 0}};
  for (const Vec3& p : j) f.joints.push_back(Vec3{cx, 0, cz} + p * scale);
  f.parents = {-1, 0, 1, 1, 1, 0, 0};
  return f;
}

// The same figure with its limbs spread along z instead of x.
viz::StickFigure person_in_z() {
  viz::StickFigure f = person();
  for (auto& p : f.joints) std::swap(p.x, p.z);
  return f;
}

viz::FigureStrip strip_of(std::vector<viz::FigurePanel> panels) {
  viz::FigureStrip s;
  s.panels = std::move(panels);
  return s;
}

// The grey of figure 0. Antialiased text passes through such greys too, so the
// strips checked with it have no title, legend or panel labels.
bool is_truth(Rgb p) { return near(p, viz::truth_colour()); }

}  // namespace

// ---------------------------------------------------------------- nice_ticks

TEST(NiceTicks, CoverTheRangeWithSteadyNiceSteps) {
  const std::vector<std::pair<double, double>> ranges = {
      {0, 1},      {0, 10},   {-3.7, 12.2}, {1e-6, 3.3e-6}, {1234, 98765}, {-1e9, 1e9}, {-5, -4.99},
      {0.1, 0.35}, {-0.2, 0}, {0, 7},       {17, 23},       {1e12, 1e13},  {-1, 1},     {2.5e-3, 9.75}};
  for (const auto& [lo, hi] : ranges)
    for (int target : {2, 4, 6, 10}) {
      SCOPED_TRACE(testing::Message() << "[" << lo << ", " << hi << "] target " << target);
      const std::vector<double> t = viz::nice_ticks(lo, hi, target);
      ASSERT_GE(t.size(), 2u);
      const double step = t[1] - t[0];
      ASSERT_GT(step, 0);
      EXPECT_LE(t.front(), lo + 1e-9 * step);
      EXPECT_GE(t.back(), hi - 1e-9 * step);
      EXPECT_GT(t[1], lo - 1e-9 * step) << "more than one tick below lo";
      EXPECT_LT(t[t.size() - 2], hi + 1e-9 * step) << "more than one tick above hi";
      for (std::size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] - t[i - 1], step, 1e-6 * step);
      // The step is 1, 2 or 5 × 10^k and every tick is a multiple of it.
      const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
      EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-6 || std::fabs(mantissa - 2) < 1e-6 || std::fabs(mantissa - 5) < 1e-6)
          << "step " << step;
      for (double v : t) EXPECT_NEAR(v / step, std::round(v / step), 1e-6) << v;
      // About `target` intervals.
      const double intervals = static_cast<double>(t.size() - 1);
      EXPECT_GE(intervals, std::max(1.0, target / 3.0));
      EXPECT_LE(intervals, 2.5 * target + 2);
    }
}

TEST(NiceTicks, KnownValues) {
  EXPECT_EQ(viz::nice_ticks(0, 10, 10), (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  EXPECT_EQ(viz::nice_ticks(0, 10, 2), (std::vector<double>{0, 5, 10}));
  EXPECT_EQ(viz::nice_ticks(0, 100, 5), (std::vector<double>{0, 20, 40, 60, 80, 100}));
  EXPECT_EQ(viz::nice_ticks(-3, 7, 5), (std::vector<double>{-4, -2, 0, 2, 4, 6, 8}));
  // Zero is exactly 0, never -0 or 1e-17.
  for (double v : viz::nice_ticks(-0.3, 0.3, 6))
    if (std::fabs(v) < 1e-3) {
      EXPECT_FALSE(std::signbit(v)) << v;
    }
}

TEST(NiceTicks, DegenerateRangeIsWidenedAroundIt) {
  for (double v : {5.0, -2.0, 0.0, 1e-7, 3e9}) {
    SCOPED_TRACE(v);
    const std::vector<double> t = viz::nice_ticks(v, v);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LT(t.front(), v);
    EXPECT_GT(t.back(), v);
    EXPECT_GT(t[1] - t[0], 0);
  }
}

TEST(NiceTicks, RejectsNonFiniteAndReversedRanges) {
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {kNaN, 1}, {0, kNaN}, {kNaN, kNaN}, {-kInf, 0}, {0, kInf}, {2, 1}, {0, -1e-9}})
    expect_error([&] { viz::nice_ticks(lo, hi); }, {"cannot place ticks on the range"});
}

TEST(NiceTicks, OutOfRangeTargetsStillCoverTheRange) {
  for (int target : {100000, 1000, 0, -7}) {
    SCOPED_TRACE(target);
    const std::vector<double> t = viz::nice_ticks(0, 1, target);
    ASSERT_GE(t.size(), 2u);
    EXPECT_LE(t.front(), 0);
    EXPECT_GE(t.back(), 1);
    EXPECT_LE(t.size(), 1000u);
  }
}

TEST(NiceTicks, RangesNearTheLargestDoubleThrowInsteadOfGivingInfiniteTicks) {
  constexpr double kMax = std::numeric_limits<double>::max();
  for (const auto& [lo, hi] :
       std::vector<std::pair<double, double>>{{kMax, kMax}, {0, kMax}, {-kMax, 0}, {-kMax, kMax}})
    expect_error([&] { viz::nice_ticks(lo, hi); }, {"cannot place ticks on the range"});
  const std::vector<double> t = viz::nice_ticks(1e308, 1.5e308);  // large but with room above
  for (double v : t) EXPECT_TRUE(std::isfinite(v)) << v;
  EXPECT_LE(t.front(), 1e308);
  EXPECT_GE(t.back(), 1.5e308);
  // A chart of such values is an error, not a crash.
  viz::LineChart c;
  c.series = {{"", {0}, {kMax}}};
  EXPECT_THROW(viz::render_line_chart_png(c), troupe::base::Error);
  c.series = {{"", {0, 1}, {0, kMax}}};
  EXPECT_THROW(viz::render_line_chart_png(c), troupe::base::Error);
}

// ---------------------------------------------------------------- colours

TEST(SeriesColour, OkabeItoPaletteRepeatingAfterEight) {
  EXPECT_EQ(viz::series_colour(0), (Rgb{0x00, 0x72, 0xB2}));
  EXPECT_EQ(viz::series_colour(1), (Rgb{0xD5, 0x5E, 0x00}));
  EXPECT_EQ(viz::series_colour(6), (Rgb{0x00, 0x00, 0x00}));
  EXPECT_EQ(viz::series_colour(7), (Rgb{0xF0, 0xE4, 0x42}));
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(viz::series_colour(i + 8), viz::series_colour(i));
    EXPECT_EQ(viz::series_colour(i + 800), viz::series_colour(i));
    for (std::size_t j = 0; j < i; ++j) EXPECT_FALSE(viz::series_colour(i) == viz::series_colour(j)) << i << " " << j;
    EXPECT_FALSE(viz::series_colour(i) == viz::truth_colour());
  }
  EXPECT_EQ(viz::truth_colour(), (Rgb{0x99, 0x99, 0x99}));
}

// ---------------------------------------------------------------- line charts

TEST(LineChart, PngOfTheRequestedSize) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{960, 540}, {100, 100}, {1234, 321}, {300, 900}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    expect_png(viz::render_line_chart_png(two_lines(), w, h), w, h);
  }
  expect_png(viz::render_line_chart_png(two_lines()), 960, 540);  // the defaults
}

TEST(LineChart, RenderingIsDeterministic) {
  EXPECT_EQ(viz::render_line_chart_png(two_lines()), viz::render_line_chart_png(two_lines()));
}

TEST(LineChart, EachSeriesIsDrawnInItsColour) {
  const Image img = expect_png(viz::render_line_chart_png(two_lines()), 960, 540);
  const Found a = find_colour(img, viz::series_colour(0)), b = find_colour(img, viz::series_colour(1));
  EXPECT_GT(a.count, 300);
  EXPECT_GT(b.count, 300);
  EXPECT_EQ(find_colour(img, viz::series_colour(2)).count, 0) << "no third series";
  // Both lines span most of the width; series 0 rises (image y grows downward), series 1 falls.
  EXPECT_GT(a.w(), 960 / 2);
  EXPECT_GT(b.w(), 960 / 2);
  EXPECT_NEAR(a.min_x, b.min_x, 4);
  EXPECT_NEAR(a.max_x, b.max_x, 4);
  auto rows_at = [&](Rgb c, int x) {
    std::vector<int> ys;
    for (int y = 0; y < img.height; ++y)
      if (near(img.at(x, y), c)) ys.push_back(y);
    return ys;
  };
  const auto a_left = rows_at(viz::series_colour(0), a.min_x + 10),
             a_right = rows_at(viz::series_colour(0), a.max_x - 10);
  ASSERT_FALSE(a_left.empty());
  ASSERT_FALSE(a_right.empty());
  EXPECT_GT(a_left.front(), a_right.front() + 100);
  const auto b_left = rows_at(viz::series_colour(1), b.min_x + 10),
             b_right = rows_at(viz::series_colour(1), b.max_x - 10);
  ASSERT_FALSE(b_left.empty());
  ASSERT_FALSE(b_right.empty());
  EXPECT_LT(b_left.front() + 100, b_right.front());
}

TEST(LineChart, ManySeriesCycleThroughThePalette) {
  viz::LineChart c;
  for (int k = 0; k < 8; ++k) c.series.push_back(ramp("", 5, 1.0, 3.0 * k));
  const Image img = expect_png(viz::render_line_chart_png(c), 960, 540);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_GT(find_colour(img, viz::series_colour(k)).count, 50) << k;
}

TEST(LineChart, NonFiniteValuesAreSkippedAndBreakTheLine) {
  for (bool in_x : {false, true})
    for (double bad : {kNaN, kInf, -kInf}) {
      SCOPED_TRACE(testing::Message() << (in_x ? "x " : "y ") << bad);
      viz::LineChart whole, broken;
      whole.series = {ramp("", 11, 1.0)};
      broken.series = whole.series;
      (in_x ? broken.series[0].x : broken.series[0].y)[5] = bad;
      const Image w = expect_png(viz::render_line_chart_png(whole), 960, 540);
      const Image b = expect_png(viz::render_line_chart_png(broken), 960, 540);
      const Rgb c = viz::series_colour(0);
      const Found fw = find_colour(w, c), fb = find_colour(b, c);
      ASSERT_GT(fb.count, 200);
      // Same axes (the skipped point lies inside them), so the same ends ...
      EXPECT_EQ(fw.min_x, fb.min_x);
      EXPECT_EQ(fw.max_x, fb.max_x);
      // ... but no line between x = 4 and x = 6.
      const int mid = (fb.min_x + fb.max_x) / 2, tenth = (fb.max_x - fb.min_x) / 10;
      for (int x = mid - tenth / 2; x <= mid + tenth / 2; ++x) {
        EXPECT_TRUE(column_has(w, x, c)) << x;
        EXPECT_FALSE(column_has(b, x, c)) << x;
      }
      EXPECT_TRUE(column_has(b, mid - tenth - 3, c));
      EXPECT_TRUE(column_has(b, mid + tenth + 3, c));
    }
}

TEST(LineChart, ALonePointGetsAMarker) {
  viz::LineChart c;
  c.series = {{"", {0, 1, 2}, {kNaN, 5, kNaN}}};
  const Image img = expect_png(viz::render_line_chart_png(c), 960, 540);
  const Found f = find_colour(img, viz::series_colour(0));
  EXPECT_GT(f.count, 10);
  EXPECT_LE(f.w(), 12);
  EXPECT_LE(f.h(), 12);
}

TEST(LineChart, PointMarkersAddPixels) {
  viz::LineChart c;
  c.series = {ramp("", 6, 2.0)};
  const long plain = find_colour(decode(viz::render_line_chart_png(c)), viz::series_colour(0)).count;
  c.points = true;
  const long marked = find_colour(decode(viz::render_line_chart_png(c)), viz::series_colour(0)).count;
  EXPECT_GT(marked, plain + 6 * 10);
}

TEST(LineChart, LegendOnlyForNamedSeries) {
  viz::LineChart c;
  c.series = {{"", {0, 1}, {0, 100}}, {"", {0, 1}, {100, 0}}};  // steep lines: no long horizontal run
  const Image unnamed = expect_png(viz::render_line_chart_png(c), 960, 540);
  EXPECT_LT(longest_row_run(unnamed, viz::series_colour(1)), 15);
  c.series[1].name = "kcca";
  const Image named = expect_png(viz::render_line_chart_png(c), 960, 540);
  EXPECT_GE(longest_row_run(named, viz::series_colour(1)), 20) << "no legend swatch for series 1";
  EXPECT_LT(longest_row_run(named, viz::series_colour(0)), 15) << "a legend swatch for unnamed series 0";
  // The legend takes room at the right: the lines end further left.
  EXPECT_LT(find_colour(named, viz::series_colour(0)).max_x + 40, find_colour(unnamed, viz::series_colour(0)).max_x);
}

TEST(LineChart, OddTextIsDrawnNotRejected) {
  viz::LineChart c = two_lines();
  c.title = std::string("bad \xff\xfe bytes \x1b[31m and a very long title ") + std::string(300, 'x');
  c.x_label =
      "H\xc3\xbc"
      "fte \xe2\x80\xa6";
  c.y_label = std::string(500, 'y');
  c.series[0].name = std::string(200, 'n');
  c.series[1].name = "\xc3";
  expect_png(viz::render_line_chart_png(c, 400, 300), 400, 300);
}

TEST(LineChart, LogAxesSkipValuesAtOrBelowZero) {
  viz::LineChart c;
  c.log_y = true;
  // Series 0 has drawable points only at x = 1..3; series 1 spans x = 0..4.
  c.series = {{"", {0, 1, 2, 3, 4}, {0, 10, 100, 1000, -5}}, {"", {0, 4}, {1000, 1}}};
  const Image img = expect_png(viz::render_line_chart_png(c), 960, 540);
  const Found a = find_colour(img, viz::series_colour(0)), b = find_colour(img, viz::series_colour(1));
  ASSERT_GT(a.count, 100);
  ASSERT_GT(b.count, 100);
  const double quarter = (b.max_x - b.min_x) / 4.0;
  EXPECT_NEAR(a.min_x - b.min_x, quarter, 8);
  EXPECT_NEAR(b.max_x - a.max_x, quarter, 8);
  // 10, 100, 1000 are evenly spaced on a log axis: the line is straight, so the
  // middle of its columns is the middle of its rows.
  const int mid_x = (a.min_x + a.max_x) / 2;
  std::vector<int> ys;
  for (int y = 0; y < img.height; ++y)
    if (near(img.at(mid_x, y), viz::series_colour(0))) ys.push_back(y);
  ASSERT_FALSE(ys.empty());
  EXPECT_NEAR(ys[ys.size() / 2], (a.min_y + a.max_y) / 2.0, 4);

  viz::LineChart x_log;
  x_log.log_x = true;
  x_log.series = {{"", {-1, 0, 1, 10, 100}, {1, 2, 3, 4, 5}}};
  expect_png(viz::render_line_chart_png(x_log), 960, 540);
}

TEST(LineChart, LogAxesOverManyDecadesAndTinyRanges) {
  for (const auto& ys : std::vector<std::vector<double>>{{1e-300, 1e300}, {5, 5}, {2, 3}, {1e-9, 2e-9, 1e-3}}) {
    viz::LineChart c;
    c.log_x = c.log_y = true;
    c.series = {{"", {}, ys}};
    for (std::size_t i = 0; i < ys.size(); ++i) c.series[0].x.push_back(static_cast<double>(i + 1));
    const Image img = expect_png(viz::render_line_chart_png(c), 960, 540);
    EXPECT_GT(find_colour(img, viz::series_colour(0)).count, 10) << ys.front() << ".." << ys.back();
  }
}

TEST(LineChart, NothingToPlotNamesTheChart) {
  viz::LineChart c;
  c.title = "Error over time";
  expect_error([&] { viz::render_line_chart_png(c); }, {"line chart 'Error over time'", "no series"});
  c.series = {{"a", {0, 1, 2}, {kNaN, kNaN, kNaN}}, {"b", {}, {}}, {"c", {kInf, kNaN}, {1, 2}}};
  expect_error([&] { viz::render_line_chart_png(c); },
               {"line chart 'Error over time'", "nothing to plot", "no finite point"});
  c.log_y = true;
  c.series = {{"a", {0, 1, 2}, {0, -1, kNaN}}};
  expect_error([&] { viz::render_line_chart_png(c); }, {"line chart 'Error over time'", "log axes"});
  c.title = "";
  expect_error([&] { viz::render_line_chart_png(c); }, {"line chart: nothing to plot"});
  c.title = "t\xff";
  expect_error([&] { viz::render_line_chart_png(c); }, {"line chart 't\\xff'"});
}

TEST(LineChart, XAndYOfDifferentSizesThrow) {
  viz::LineChart c = two_lines();
  c.series[1].name = "kcca";
  c.series[1].y.pop_back();
  expect_error([&] { viz::render_line_chart_png(c); },
               {"line chart 'Error per frame'", "series 'kcca' has 11 x values but 10 y values"});
}

// ---------------------------------------------------------------- bar charts

TEST(BarChart, PngOfTheRequestedSize) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{960, 540}, {100, 100}, {777, 1333}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    expect_png(viz::render_bar_chart_png(bars(), w, h), w, h);
  }
  expect_png(viz::render_bar_chart_png(bars()), 960, 540);
}

TEST(BarChart, BarHeightsFollowTheValues) {
  const Image img = expect_png(viz::render_bar_chart_png(bars()), 960, 540);
  const Rgb c = viz::series_colour(0);
  const auto runs = column_runs(img, c);
  ASSERT_EQ(runs.size(), 3u);
  std::vector<Found> bar;
  for (const auto& [x0, x1] : runs) bar.push_back(find_colour(img, c, x0, x1 + 1));
  // One bottom (the zero line), heights 1 : 2 : 3, equal widths, left to right.
  EXPECT_NEAR(bar[0].max_y, bar[2].max_y, 1);
  EXPECT_NEAR(bar[1].max_y, bar[2].max_y, 1);
  EXPECT_GT(bar[0].h(), 60);
  EXPECT_NEAR(bar[1].h(), 2.0 * bar[0].h(), 3);
  EXPECT_NEAR(bar[2].h(), 3.0 * bar[0].h(), 3);
  EXPECT_NEAR(bar[0].w(), bar[1].w(), 2);
  EXPECT_NEAR(bar[0].w(), bar[2].w(), 2);
  EXPECT_LT(bar[0].max_x, bar[1].min_x);
  EXPECT_LT(bar[1].max_x, bar[2].min_x);
  // Solid fills: the bar is (nearly) all of its box.
  EXPECT_GT(bar[2].count, static_cast<long>(0.9 * bar[2].w() * bar[2].h()));
}

TEST(BarChart, GroupedSeriesInTheirColours) {
  viz::BarChart c = bars();
  c.series.push_back({"", {3, 1, 2}});
  c.series.push_back({"", {2, 2, 2}});
  const Image img = expect_png(viz::render_bar_chart_png(c), 960, 540);
  for (std::size_t k = 0; k < 3; ++k) {
    const auto runs = column_runs(img, viz::series_colour(k));
    EXPECT_EQ(runs.size(), 3u) << k;
  }
  // Within a category, series 0 then 1 then 2 from left to right.
  const auto r0 = column_runs(img, viz::series_colour(0)), r1 = column_runs(img, viz::series_colour(1)),
             r2 = column_runs(img, viz::series_colour(2));
  ASSERT_EQ(r0.size(), 3u);
  ASSERT_EQ(r1.size(), 3u);
  ASSERT_EQ(r2.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_LT(r0[i].second, r1[i].first);
    EXPECT_LT(r1[i].second, r2[i].first);
  }
}

TEST(BarChart, NegativeBarsHangBelowZero) {
  viz::BarChart c = bars();
  c.categories = {"gain", "loss"};
  c.series = {{"", {2, -1}}};
  const Image img = expect_png(viz::render_bar_chart_png(c), 960, 540);
  const Rgb col = viz::series_colour(0);
  const auto runs = column_runs(img, col);
  ASSERT_EQ(runs.size(), 2u);
  const Found up = find_colour(img, col, runs[0].first, runs[0].second + 1);
  const Found down = find_colour(img, col, runs[1].first, runs[1].second + 1);
  EXPECT_NEAR(down.min_y, up.max_y, 4) << "both bars start at the zero line";
  EXPECT_NEAR(up.h(), 2.0 * down.h(), 4);
}

TEST(BarChart, NonFiniteValuesLeaveAGap) {
  viz::BarChart c = bars();
  c.series[0].values = {1, kNaN, 3};
  const Image img = expect_png(viz::render_bar_chart_png(c), 960, 540);
  const auto runs = column_runs(img, viz::series_colour(0));
  ASSERT_EQ(runs.size(), 2u);
  const auto full = column_runs(decode(viz::render_bar_chart_png(bars())), viz::series_colour(0));
  ASSERT_EQ(full.size(), 3u);
  EXPECT_EQ(runs[0], full[0]);
  EXPECT_EQ(runs[1], full[2]);
  c.series[0].values = {kInf, 2, -kInf};
  EXPECT_EQ(column_runs(decode(viz::render_bar_chart_png(c)), viz::series_colour(0)).size(), 1u);
}

TEST(BarChart, LegendValueLabelsAndCrowdedCategories) {
  viz::BarChart c = bars();
  c.series[0].name = "knn";
  c.series.push_back({"kcca", {1.5, 2.5, 0.25}});
  c.value_labels = true;
  const Image labelled = expect_png(viz::render_bar_chart_png(c), 960, 540);
  EXPECT_EQ(column_runs(labelled, viz::series_colour(1)).size(), 4u) << "three bars and a legend swatch";

  viz::BarChart crowded;
  crowded.title = "many";
  for (int i = 0; i < 300; ++i) crowded.categories.push_back("dataset-1_walk_normal_" + std::to_string(i) + ".bvh");
  crowded.series = {{"", std::vector<double>(300, 1.0)}, {"", std::vector<double>(300, -2.0)}};
  crowded.value_labels = true;
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{960, 540}, {100, 100}, {3000, 400}})
    expect_png(viz::render_bar_chart_png(crowded, w, h), w, h);

  viz::BarChart zeros = bars();
  zeros.series[0].values = {0, 0, 0};
  zeros.value_labels = true;
  expect_png(viz::render_bar_chart_png(zeros), 960, 540);
}

TEST(BarChart, BadInputThrows) {
  viz::BarChart c = bars();
  c.series = {};
  expect_error([&] { viz::render_bar_chart_png(c); }, {"bar chart 'Mean error'", "no series"});
  c = bars();
  c.categories = {};
  c.series[0].values = {};
  expect_error([&] { viz::render_bar_chart_png(c); }, {"bar chart 'Mean error'", "no categories"});
  c = bars();
  c.series.push_back({"kcca", {1, 2}});
  expect_error([&] { viz::render_bar_chart_png(c); },
               {"bar chart 'Mean error'", "series 'kcca' has 2 values for 3 categories"});
  c = bars();
  c.series[0].values = {kNaN, kInf, -kInf};
  expect_error([&] { viz::render_bar_chart_png(c); }, {"bar chart 'Mean error'", "no finite value"});
}

// ---------------------------------------------------------------- figure strips

TEST(FigureStrip, PngIsPanelWidthTimesPanels) {
  viz::FigureStrip s = strip_of({{"a", {person()}}, {"b", {person()}}, {"c", {person()}}});
  s.title = "walk";
  s.legend = {"ground truth", "kcca"};
  expect_png(viz::render_figure_strip_png(s), 3 * 220, 420);
  expect_png(viz::render_figure_strip_png(s, 100, 100), 300, 100);
  expect_png(viz::render_figure_strip_png(s, 513, 999), 3 * 513, 999);
  expect_png(viz::render_figure_strip_png(strip_of({{"", {person()}}}), 8000, 100), 8000, 100);
}

TEST(FigureStrip, TruthInGreyReconstructionsInSeriesColours) {
  viz::StickFigure knn = person(), kcca = person();
  knn.joints[3].x -= 10;   // a slightly different left hand
  kcca.joints[4].y += 15;  // and right hand
  const viz::FigureStrip s = strip_of({{"", {person(), knn, kcca}}});
  const Image img = expect_png(viz::render_figure_strip_png(s), 220, 420);
  EXPECT_GT(scan(img, is_truth).count, 30);
  EXPECT_GT(find_colour(img, viz::series_colour(0)).count, 30);
  EXPECT_GT(find_colour(img, viz::series_colour(1)).count, 30);
  EXPECT_EQ(find_colour(img, viz::series_colour(2)).count, 0);
}

TEST(FigureStrip, FiguresAreCentredInTheirPanelsAndStandOnTheGround) {
  const int pw = 220, h = 420;
  // Wherever the figures are in the world, each is centred on its root in its panel.
  const viz::FigureStrip s =
      strip_of({{"", {person()}}, {"", {person(500, 1, -80)}}, {"", {}}, {"", {person(-1234.5, 1, 7)}}});
  const Image img = expect_png(viz::render_figure_strip_png(s, pw, h), 4 * pw, h);
  for (int p = 0; p < 4; ++p) {
    SCOPED_TRACE(p);
    const Found f = scan(img, is_truth, p * pw, (p + 1) * pw);
    if (p == 2) {
      EXPECT_EQ(f.count, 0) << "an empty panel";
      continue;
    }
    ASSERT_GT(f.count, 30);
    EXPECT_NEAR(f.mean_x(), p * pw + pw / 2.0, 2.0);
    EXPECT_GT(f.h(), h / 2) << "the figure fills the panel's height";
    // The ground line: the row of the panel with the most ground-grey pixels.
    int ground = -1;
    long best = 0;
    for (int y = 0; y < h; ++y) {
      long n = 0;
      for (int x = p * pw; x < (p + 1) * pw; ++x) n += is_ground(img.at(x, y)) ? 1 : 0;
      if (n > best) best = n, ground = y;
    }
    EXPECT_GT(best, pw / 2);
    EXPECT_NEAR(f.max_y, ground, 6) << "the feet are on the ground";
  }
}

TEST(FigureStrip, AllPanelsShareOneScale) {
  // No labels: antialiased text has greys like the truth colour.
  const viz::FigureStrip s = strip_of({{"", {person()}}, {"", {person(0, 0.5)}}});
  const Image img = expect_png(viz::render_figure_strip_png(s), 440, 420);
  const Found tall = scan(img, is_truth, 0, 220), half = scan(img, is_truth, 220, 440);
  ASSERT_GT(tall.count, 30);
  ASSERT_GT(half.count, 30);
  // Bounding boxes include the joint dots and line width: a few pixels either way.
  EXPECT_NEAR(half.h(), tall.h() / 2.0, 6);
  EXPECT_NEAR(half.w(), tall.w() / 2.0, 6);
  EXPECT_NEAR(half.max_y, tall.max_y, 2) << "same ground";
}

TEST(FigureStrip, SideViewShowsZ) {
  viz::FigureStrip s = strip_of({{"", {person_in_z()}}});
  const Found front = scan(decode(viz::render_figure_strip_png(s)), is_truth);
  s.view = viz::FigureStrip::View::side;
  const Found side = scan(decode(viz::render_figure_strip_png(s)), is_truth);
  ASSERT_GT(front.count, 10);
  ASSERT_GT(side.count, 10);
  EXPECT_LT(front.w(), 15) << "seen from the front the figure is edge on";
  EXPECT_GT(side.w(), 60);
  EXPECT_NEAR(side.h(), front.h(), 2);
  // And a figure spread in x is edge-on from the side.
  s.panels[0].figures = {person()};
  EXPECT_LT(scan(decode(viz::render_figure_strip_png(s)), is_truth).w(), 15);
}

TEST(FigureStrip, NonFiniteJointsAreSkipped) {
  viz::StickFigure f = person();
  f.joints[2] = {kNaN, 170, 0};  // the head
  f.joints[0].y = kInf;          // even the root: the figure is centred on the mean of the rest
  viz::StickFigure all_nan = person();
  for (auto& j : all_nan.joints) j = {kNaN, kNaN, kNaN};
  const viz::FigureStrip s = strip_of({{"", {f, all_nan}}, {"", {all_nan}}});
  const Image img = expect_png(viz::render_figure_strip_png(s), 440, 420);
  const Found truth = scan(img, is_truth, 0, 220);
  EXPECT_GT(truth.count, 10);
  EXPECT_NEAR(truth.mean_x(), 110, 4);
  EXPECT_EQ(find_colour(img, viz::series_colour(0)).count, 0);
  EXPECT_EQ(scan(img, is_truth, 220, 440).count, 0);
}

TEST(FigureStrip, BadParentListsThrowNamingTheFigure) {
  auto strip_with = [](viz::StickFigure bad) { return strip_of({{"", {person()}}, {"walk", {person(), bad}}}); };
  viz::StickFigure f = person();
  f.parents.pop_back();
  expect_error([&] { viz::render_figure_strip_png(strip_with(f)); },
               {"figure strip panel 2 ('walk') figure 1", "6 parent indices for 7 joints"});
  f = person();
  f.parents[3] = 7;
  expect_error([&] { viz::render_figure_strip_png(strip_with(f)); },
               {"figure strip panel 2 ('walk') figure 1", "parent index 7 of joint 3 is out of range (-1..6"});
  f.parents[3] = -2;
  expect_error([&] { viz::render_figure_strip_png(strip_with(f)); }, {"parent index -2 of joint 3 is out of range"});
  f.parents[3] = 3;
  expect_error([&] { viz::render_figure_strip_png(strip_with(f)); },
               {"parent index 3 of joint 3", "not the joint itself"});
  f = person();
  f.parents[0] = 1;
  expect_error([&] { viz::render_figure_strip_png(strip_with(f)); },
               {"figure strip panel 2 ('walk') figure 1", "no root joint"});
  f = person();
  f.parents = {};
  f.joints.clear();
  viz::FigureStrip ok = strip_with(f);  // an empty figure is allowed
  expect_png(viz::render_figure_strip_png(ok), 440, 420);
}

TEST(FigureStrip, NothingToPlotThrows) {
  viz::FigureStrip s;
  s.title = "kcca vs truth";
  expect_error([&] { viz::render_figure_strip_png(s); }, {"figure strip 'kcca vs truth'", "no panels"});
  viz::StickFigure f = person();
  for (auto& j : f.joints) j.y = kNaN;
  s.panels = {{"", {f}}, {"", {}}};
  expect_error([&] { viz::render_figure_strip_png(s); }, {"figure strip 'kcca vs truth'", "no finite joint position"});
}

// ---------------------------------------------------------------- sizes

TEST(ImageSize, OutsideTheRangeThrows) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{99, 540},
                                                             {960, 99},
                                                             {8001, 540},
                                                             {960, 8001},
                                                             {0, 0},
                                                             {-100, 540},
                                                             {960, std::numeric_limits<int>::min()}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    expect_error([&] { viz::render_line_chart_png(two_lines(), w, h); },
                 {"line chart size " + size, "outside 100..8000 pixels"});
    expect_error([&] { viz::render_bar_chart_png(bars(), w, h); }, {"bar chart size " + size, "outside 100..8000"});
    expect_error(
        [&] {
          viz::render_figure_strip_png(strip_of({{"", {person()}}}), w, h);
        },
        {"figure strip panel size " + size, "outside 100..8000"});
  }
  // The limits themselves are allowed.
  expect_png(viz::render_line_chart_png(two_lines(), 8000, 100), 8000, 100);
  expect_png(viz::render_bar_chart_png(bars(), 100, 8000), 100, 8000);
}

TEST(ImageSize, StripWiderThan32000Throws) {
  std::vector<viz::FigurePanel> panels(5, viz::FigurePanel{"", {person()}});
  expect_error([&] { viz::render_figure_strip_png(strip_of(panels), 6401, 100); },
               {"figure strip of 5 panels would be 32005 pixels wide", "32000"});
  expect_png(viz::render_figure_strip_png(strip_of(panels), 6400, 100), 32000, 100);
}

// ---------------------------------------------------------------- writing files

TEST(WritePng, WritesTheRenderedBytesAtomically) {
  troupe::test::ScratchDir dir("plot");
  const std::string line = dir.file("line.png"), bar = dir.file("bar.png"), strip = dir.file("strip.png");
  const viz::FigureStrip s = strip_of({{"a", {person()}}, {"b", {person(), person(3)}}});
  viz::write_line_chart_png(two_lines(), line, 640, 360);
  viz::write_bar_chart_png(bars(), bar, 500, 300);
  viz::write_figure_strip_png(s, strip, 150, 300);
  EXPECT_EQ(troupe::base::read_file(line), viz::render_line_chart_png(two_lines(), 640, 360));
  EXPECT_EQ(troupe::base::read_file(bar), viz::render_bar_chart_png(bars(), 500, 300));
  EXPECT_EQ(troupe::base::read_file(strip), viz::render_figure_strip_png(s, 150, 300));
  expect_png(troupe::base::read_file(strip), 300, 300);
  // Only the three files: no temporary left behind.
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"bar.png", "line.png", "strip.png"}));

  // Overwriting replaces the file.
  viz::write_line_chart_png(two_lines(), line, 300, 200);
  expect_png(troupe::base::read_file(line), 300, 200);
}

TEST(WritePng, FailuresLeaveTheTargetUntouched) {
  troupe::test::ScratchDir dir("plot-fail");
  const std::string path = dir.file("chart.png");
  viz::write_bar_chart_png(bars(), path);
  const std::string before = troupe::base::read_file(path);
  viz::BarChart bad = bars();
  bad.series[0].values.pop_back();
  EXPECT_THROW(viz::write_bar_chart_png(bad, path), troupe::base::Error);
  EXPECT_THROW(viz::write_line_chart_png(two_lines(), path, 50, 50), troupe::base::Error);
  EXPECT_THROW(viz::write_figure_strip_png(viz::FigureStrip{}, path), troupe::base::Error);
  EXPECT_EQ(troupe::base::read_file(path), before);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1);
  // A missing folder is an error, not a crash, and creates nothing.
  EXPECT_THROW(viz::write_line_chart_png(two_lines(), dir.file("no/such/dir/x.png")), troupe::base::Error);
  EXPECT_FALSE(std::filesystem::exists(dir.file("no")));
}
