// Axes, text and series checks of the SVG writer (svg_layout.hpp says what each is for).
#include "svg_layout.hpp"

#include <cstdio>
#include <stdexcept>

namespace scaleup::report {
namespace detail {

std::string escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string format(const char* pattern, double v) {
  char text[48];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}
std::string px(double v) { return format("%.2f", v); }  // 1/100 pixel is below what any screen shows

double text_width(std::string_view text, double size) {
  const auto glyphs = std::count_if(text.begin(), text.end(),
                                    [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; });
  return 0.57 * size * static_cast<double>(glyphs);
}

// The 1-2-5 step whose number of intervals over [lo, hi] is closest to `target` (ties: the larger).
double nice_step(double lo, double hi, int target) {
  const double raw = (hi - lo) / std::max(target, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double best = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    const double step = m * magnitude;
    if (std::abs((hi - lo) / step - target) <= std::abs((hi - lo) / best - target)) best = step;
  }
  return best;
}

bool usable_x(double x, bool log) { return std::isfinite(x) && (!log || x > 0.0); }

void check_limit(const std::optional<double>& v, const char* name, bool positive) {
  if (v && (!std::isfinite(*v) || (positive && *v <= 0.0)))
    throw std::invalid_argument(std::string("plot: ") + name + " must be finite" +
                                (positive ? " and positive on a log axis" : ""));
}

Axis linear_axis(Extent e, const std::optional<double>& fixed_lo, const std::optional<double>& fixed_hi,
                 bool start_at_zero, int target) {
  if (start_at_zero && e.lo >= 0.0 && e.lo <= 0.5 * e.hi) e.lo = 0.0;  // RSD plots start at 0
  if (!(e.hi > e.lo)) {
    const double pad = e.lo != 0.0 ? 0.1 * std::abs(e.lo) : 1.0;
    e.lo -= pad;
    e.hi += pad;
  }
  Axis a;
  a.step = nice_step(e.lo, e.hi, target);
  // A padded axis (ends on ticks) only where the caller fixed nothing; x stays tight to the data so
  // that curves against revolutions start at the frame.
  a.lo = fixed_lo.value_or(start_at_zero ? std::floor(e.lo / a.step + 1e-9) * a.step : e.lo);
  a.hi = fixed_hi.value_or(start_at_zero ? std::ceil(e.hi / a.step - 1e-9) * a.step : e.hi);
  if (!(a.hi > a.lo) || !std::isfinite(a.hi - a.lo))
    throw std::invalid_argument("plot: axis limits must be ordered and their span finite");
  a.ticks = nice_ticks(a.lo, a.hi, target);
  if (a.ticks.size() >= 2) a.step = a.ticks[1] - a.ticks[0];
  return a;
}

Axis log_axis(Extent e, const std::optional<double>& fixed_lo, const std::optional<double>& fixed_hi) {
  Axis a;
  a.log = true;
  double first = std::floor(std::log10(e.lo)), last = std::ceil(std::log10(e.hi));
  if (last <= first) last = first + 1.0;
  a.lo = fixed_lo.value_or(std::pow(10.0, first));
  a.hi = fixed_hi.value_or(std::pow(10.0, last));
  if (!(a.hi > a.lo)) throw std::invalid_argument("plot: x limits must be ordered");
  first = std::floor(std::log10(a.lo) + 1e-9);
  last = std::ceil(std::log10(a.hi) - 1e-9);
  const int every = std::max(1, static_cast<int>(std::ceil((last - first) / 8.0)));
  for (double d = first; d <= last; d += 1.0) {
    const double decade = std::pow(10.0, d);
    const bool labelled = static_cast<long>(d - first) % every == 0;
    if (decade >= a.lo * (1 - 1e-9) && decade <= a.hi * (1 + 1e-9))
      (labelled ? a.ticks : a.minor).push_back(decade);
    for (int m = 2; m <= 9; ++m)
      if (m * decade > a.lo && m * decade < a.hi) a.minor.push_back(m * decade);
  }
  return a;
}

std::string linear_label(double v, const Axis& a) {
  if (std::abs(v) < 1e-9 * a.step) return "0";
  if (std::max(std::abs(a.lo), std::abs(a.hi)) >= 1e6 || a.step < 1e-5) return format("%.3g", v);
  const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(a.step) + 1e-9)), 0, 9);
  char text[48];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

std::vector<std::vector<Point>> runs(const std::vector<double>& xs, const std::vector<double>& ys,
                                     bool log) {
  std::vector<std::vector<Point>> out(1);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (usable_x(xs[i], log) && std::isfinite(ys[i])) {
      out.back().push_back({xs[i], ys[i]});
    } else if (!out.back().empty()) {
      out.emplace_back();
    }
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

std::vector<Band> band_runs(const Series& s, bool log) {
  std::vector<Band> out;
  if (!s.y_low || !s.y_high) return out;
  bool open = false;
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const double lo = (*s.y_low)[i], hi = (*s.y_high)[i];
    if (usable_x(s.x[i], log) && std::isfinite(lo) && std::isfinite(hi)) {
      if (!open) out.emplace_back();
      open = true;
      out.back().x.push_back(s.x[i]);
      out.back().low.push_back(lo);
      out.back().high.push_back(hi);
    } else {
      open = false;
    }
  }
  // A lone point has no width to shade.
  out.erase(std::remove_if(out.begin(), out.end(), [](const Band& b) { return b.x.size() < 2; }),
            out.end());
  return out;
}

void check_series(const Series& s, std::size_t index) {
  const std::string name = "plot series " + std::to_string(index) + " (" + s.label + ")";
  if (s.x.size() != s.y.size()) throw std::invalid_argument(name + ": x and y differ in length");
  if (s.y_low.has_value() != s.y_high.has_value())
    throw std::invalid_argument(name + ": a band needs both y_low and y_high");
  if (s.y_low && (s.y_low->size() != s.x.size() || s.y_high->size() != s.x.size()))
    throw std::invalid_argument(name + ": band and x differ in length");
  if (s.point_labels.size() > s.x.size())
    throw std::invalid_argument(name + ": more point labels than points");
  if (!s.y_error.empty() && s.y_error.size() != s.x.size())
    throw std::invalid_argument(name + ": error bars and x differ in length");
}

std::string svg_open(const std::string& title) {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"720\" height=\"480\" "
         "viewBox=\"0 0 720 480\" font-family=\"DejaVu Sans, Verdana, Arial, sans-serif\" "
         "font-size=\"12\">\n<title>" + escape(title) + "</title>\n"
         "<rect width=\"720\" height=\"480\" fill=\"white\"/>\n";
}

std::string text(const std::string& cls, double x, double y, const std::string& anchor,
                 const std::string& content, const std::string& extra) {
  return "<text class=\"" + cls + "\" x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" +
         anchor + "\"" + extra + ">" + content + "</text>\n";
}

std::string no_data(const Plot& plot) {
  return svg_open(plot.title) + text("title", 360, 26, "middle", escape(plot.title), " font-size=\"15\" font-weight=\"bold\"") +
         "<rect class=\"frame\" x=\"60\" y=\"44\" width=\"636\" height=\"378\" fill=\"none\" stroke=\"#999999\"/>\n" +
         text("no-data", 378, 240, "middle", "no data", " font-size=\"16\" fill=\"#666666\"") + "</svg>\n";
}

std::string line(const std::string& cls, double x1, double y1, double x2, double y2,
                 const std::string& style) {
  return "<line class=\"" + cls + "\" x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) +
         "\" y2=\"" + px(y2) + "\" " + style + "/>\n";
}

}  // namespace detail

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) return {};
  const double step = detail::nice_step(lo, hi, target);
  std::vector<double> ticks;
  // Integer multiples of the step, so that 0.1 + 0.2 rounding never shows as 0.30000000000000004.
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + 1e-9 * step; k += 1.0)
    ticks.push_back(std::abs(k) < 0.5 ? 0.0 : k * step);
  return ticks;
}

}  // namespace scaleup::report
