// Line and scatter plots for the reports (RSD against revolutions or time, RSD against Fr on a log
// axis, error against wall time) as standalone SVG files: standard library only, rendered alike
// by browsers and rsvg-convert.
//
// What a reader (or a test) can rely on in the SVG:
// - a 720 x 480 viewBox; text is XML-escaped; no NaN or infinity is ever written;
// - each series is exactly ONE <path class="curve"> (gaps at non-finite points are breaks inside
//   that path), and no other element of the file is a <path>, so curves can be counted as paths;
// - a scatter series (line = false) still has its one path, with an empty d;
// - bands are <polygon class="band">, markers <circle class="marker">, error bars
//   <line class="errorbar"> (clipped to the y axis), point labels
//   <text class="point-label">, grid and axes <line> and <rect>; the reference lines are
//   <line class="hline"> / <line class="vline">;
// - tick labels are <text class="tick x"> / <text class="tick y"> with data-value="the number";
// - a plot without a single finite point is still a valid SVG; it says "no data" and has no curve.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace scaleup::report {

struct Series {
  std::string label;                                 // legend text; empty: not in the legend
  std::vector<double> x, y;                          // equal lengths
  std::optional<std::vector<double>> y_low, y_high;  // a shaded band, e.g. replicate min..max
  std::string colour;                                // CSS colour; empty: the next palette colour
  bool dashed = false;
  bool markers = false;
  bool line = true;                       // false: a scatter (markers, and its path left empty)
  std::vector<std::string> point_labels;  // text beside point k; empty or missing: none
  std::vector<double> y_error;            // error bar half-height at point k; empty: none
};

// A labelled reference line across the plot, e.g. the RSD = 0.1 criterion of Section 4.1.
struct HorizontalLine {
  double y = 0.0;
  std::string label;
  std::string colour;  // empty: dark grey
};

// A labelled vertical line, e.g. the end of spray.
struct VerticalLine {
  double x = 0.0;
  std::string label;
  std::string colour;  // empty: dark grey
};

struct Plot {
  std::string title, x_label, y_label;  // labels with their units, e.g. "Drum revolutions (-)"
  bool log_x = false;                   // decades on x, for Froude sweeps; x <= 0 is skipped
  std::optional<double> x_min, x_max, y_min, y_max;  // fixed limits; what lies beyond is clipped
  std::vector<Series> series;
  std::vector<HorizontalLine> hlines;
  std::vector<VerticalLine> vlines;
};

// Throws std::invalid_argument when a series' x, y (and band) lengths differ or a fixed limit is
// not finite or not ordered: those are programming errors, unlike non-finite data, which is skipped.
std::string render_svg(const Plot& plot);

// render_svg written through scaleup::cli::write_file_atomically: never half-written.
void write_svg(const std::string& path, const Plot& plot);

// Tick values at 1, 2 or 5 times a power of ten, about `target` of them, within [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace scaleup::report
