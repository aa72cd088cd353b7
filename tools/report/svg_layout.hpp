// The parts of the SVG writer that svg_plot.cpp (the drawing) and svg_parts.cpp (axes, text,
// series checks) share; internal to tools/report, not for the commands.
#pragma once

#include "svg_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace scaleup::report::detail {

inline constexpr double canvas_width = 720.0, canvas_height = 480.0;
inline constexpr double font_size = 12.0;
inline constexpr const char* reference_grey = "#444444";
// Okabe & Ito's colour-blind-safe palette, without its yellow (#F0E442), which is unreadable on white.
inline constexpr std::array<const char*, 7> palette{"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                             "#E69F00", "#56B4E9", "#000000"};

std::string escape(std::string_view text);
std::string format(const char* pattern, double v);
std::string px(double v);  // 1/100 pixel is below what any screen shows
// Width estimate for layout: DejaVu Sans runs about 0.52 em per lowercase glyph and 0.64 em per digit
// or capital; 0.57 em keeps mixed labels inside their box. UTF-8 continuation bytes are not glyphs.
double text_width(std::string_view text, double size = font_size);
// The 1-2-5 step whose number of intervals over [lo, hi] is closest to `target` (ties: the larger).
double nice_step(double lo, double hi, int target);

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

struct Axis {
  double lo = 0.0, hi = 1.0;  // data values at the ends
  bool log = false;
  std::vector<double> ticks, minor;
  double step = 1.0;  // linear tick spacing, for the labels' decimals
  double fraction(double v) const {  // 0 at lo, 1 at hi
    return log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo))
               : (v - lo) / (hi - lo);
  }
};

bool usable_x(double x, bool log);
void check_limit(const std::optional<double>& v, const char* name, bool positive);
Axis linear_axis(Extent e, const std::optional<double>& fixed_lo,
                 const std::optional<double>& fixed_hi, bool start_at_zero, int target);
Axis log_axis(Extent e, const std::optional<double>& fixed_lo, const std::optional<double>& fixed_hi);
std::string linear_label(double v, const Axis& a);

struct Frame {
  double left = 0, right = 0, top = 44, bottom = canvas_height - 58;
  double x(const Axis& a, double v) const { return left + a.fraction(v) * (right - left); }
  double y(const Axis& a, double v) const { return bottom - a.fraction(v) * (bottom - top); }
};

// Which parts of the plot area are drawn on, in cells of 8 px, so that the legend can be put where
// it hides nothing.
class Occupancy {
 public:
  explicit Occupancy(const Frame& f)
      : f_(f), cols_(static_cast<int>((f.right - f.left) / cell) + 1),
        rows_(static_cast<int>((f.bottom - f.top) / cell) + 1), used_(cols_ * rows_, false) {}
  void mark(double x, double y) {
    const int c = static_cast<int>((x - f_.left) / cell), r = static_cast<int>((y - f_.top) / cell);
    if (c >= 0 && c < cols_ && r >= 0 && r < rows_) used_[r * cols_ + c] = true;
  }
  void segment(double x0, double y0, double x1, double y1) {
    const int n = 1 + static_cast<int>(std::hypot(x1 - x0, y1 - y0) / 3.0);
    for (int i = 0; i <= n; ++i) mark(x0 + (x1 - x0) * i / n, y0 + (y1 - y0) * i / n);
  }
  void box(double x0, double y0, double x1, double y1) {
    for (double y = y0; y <= y1 + cell; y += cell / 2)
      for (double x = x0; x <= x1 + cell; x += cell / 2) mark(std::min(x, x1), std::min(y, y1));
  }
  int count(double x0, double y0, double x1, double y1) const {
    int n = 0;
    for (int r = 0; r < rows_; ++r)
      for (int c = 0; c < cols_; ++c) {
        const double cx = f_.left + c * cell, cy = f_.top + r * cell;
        if (used_[r * cols_ + c] && cx + cell > x0 && cx < x1 && cy + cell > y0 && cy < y1) ++n;
      }
    return n;
  }

 private:
  static constexpr double cell = 8.0;
  Frame f_;
  int cols_, rows_;
  std::vector<bool> used_;
};

struct Point {
  double x, y;
};

// The drawable points of a series as runs between non-finite values (a gap breaks the line).
std::vector<std::vector<Point>> runs(const std::vector<double>& xs, const std::vector<double>& ys,
                                     bool log);
struct Band {  // one run of a band: x, low, high
  std::vector<double> x, low, high;
};
std::vector<Band> band_runs(const Series& s, bool log);
void check_series(const Series& s, std::size_t index);

std::string svg_open(const std::string& title);
std::string text(const std::string& cls, double x, double y, const std::string& anchor,
                 const std::string& content, const std::string& extra = "");
std::string no_data(const Plot& plot);
// The line-drawing part of an SVG element: coordinates from (x1, y1) to (x2, y2).
std::string line(const std::string& cls, double x1, double y1, double x2, double y2,
                 const std::string& style);

}  // namespace scaleup::report::detail
