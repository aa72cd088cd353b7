// SVG line plots for the reports; what the file promises its readers is listed in svg_plot.hpp.
#include "svg_layout.hpp"

#include "output_files.hpp"

#include <stdexcept>

namespace scaleup::report {

namespace {

using namespace detail;

struct Legend {
  std::vector<std::size_t> entries;  // the labelled series
  double width = 0.0, height = 0.0;
};

Legend legend_of(const Plot& plot) {
  Legend l;
  double widest = 0.0;
  for (std::size_t i = 0; i < plot.series.size(); ++i)
    if (!plot.series[i].label.empty()) {
      l.entries.push_back(i);
      widest = std::max(widest, text_width(plot.series[i].label));
    }
  l.width = 8 + 26 + 6 + widest + 8;  // padding, swatch, gap, text, padding
  l.height = 8 + 18.0 * static_cast<double>(l.entries.size());
  return l;
}

// One layout of the plot: its axes and frame, and (once the plot area is drawn) where it is drawn on.
class Drawing {
 public:
  Drawing(const Plot& plot, const Axis& ax, const Axis& ay, const Frame& frame)
      : plot_(plot), ax_(ax), ay_(ay), f_(frame), used_(frame) {}

  // From the back: grid, bands, reference lines, curves, markers, then the reference-line labels
  // (outside the clip, above everything). Records what it draws for free_spot.
  std::string plot_area() {
    std::string out = "<defs><clipPath id=\"plot-area\"><rect x=\"" + px(f_.left - 2) + "\" y=\"" +
                      px(f_.top - 2) + "\" width=\"" + px(f_.right - f_.left + 4) + "\" height=\"" +
                      px(f_.bottom - f_.top + 4) + "\"/></clipPath></defs>\n";
    for (const double t : ax_.ticks)
      out += line("grid", f_.x(ax_, t), f_.top, f_.x(ax_, t), f_.bottom, "stroke=\"#e3e3e3\"");
    for (const double t : ay_.ticks)
      out += line("grid", f_.left, f_.y(ay_, t), f_.right, f_.y(ay_, t), "stroke=\"#e3e3e3\"");
    std::string labels;
    out += "<g clip-path=\"url(#plot-area)\">\n" + bands() + reference_lines(labels) + curves() + "</g>\n";
    return out + labels;
  }

  // The first spot inside the plot area where the legend hides nothing, if there is one.
  std::optional<Point> free_spot(const Legend& l) const {
    if (l.width >= (f_.right - f_.left) / 2) return std::nullopt;
    const double inset = 10, right = f_.right - inset - l.width, bottom = f_.bottom - inset - l.height;
    const double centre = (f_.left + f_.right - l.width) / 2;
    for (const Point p : {Point{right, f_.top + inset}, Point{f_.left + inset, f_.top + inset},
                          Point{right, bottom}, Point{f_.left + inset, bottom},
                          Point{centre, f_.top + inset}, Point{centre, bottom}})
      if (used_.count(p.x, p.y, p.x + l.width, p.y + l.height) == 0) return p;
    return std::nullopt;
  }

  // Frame, ticks and their labels, title, axis labels.
  std::string axes() const {
    const std::string dark = "stroke=\"#333333\"";
    std::string out = "<rect class=\"frame\" x=\"" + px(f_.left) + "\" y=\"" + px(f_.top) +
                      "\" width=\"" + px(f_.right - f_.left) + "\" height=\"" +
                      px(f_.bottom - f_.top) + "\" fill=\"none\" " + dark + "/>\n";
    for (const double t : ax_.minor)
      out += line("tickmark minor", f_.x(ax_, t), f_.bottom, f_.x(ax_, t), f_.bottom + 3, dark);
    for (const double t : ax_.ticks) {
      const double x = f_.x(ax_, t);
      out += line("tickmark", x, f_.bottom, x, f_.bottom + 5, dark);
      const std::string value = " data-value=\"" + format("%.10g", t) + "\"";
      if (ax_.log) {
        // 10 with a raised exponent; U+2212 is the typographic minus.
        const long e = std::lround(std::log10(t));
        const std::string exponent = (e < 0 ? "\u2212" : "") + std::to_string(std::labs(e));
        out += text("tick x", x, f_.bottom + 19, "middle",
                    "10<tspan dy=\"-6\" font-size=\"9\">" + exponent + "</tspan>", value);
      } else {
        out += text("tick x", x, f_.bottom + 18, "middle", linear_label(t, ax_), value);
      }
    }
    for (const double t : ay_.ticks) {
      const double y = f_.y(ay_, t);
      out += line("tickmark", f_.left - 5, y, f_.left, y, dark);
      out += text("tick y", f_.left - 8, y + 4, "end", linear_label(t, ay_),
                  " data-value=\"" + format("%.10g", t) + "\"");
    }
    const double mid_x = (f_.left + f_.right) / 2, mid_y = (f_.top + f_.bottom) / 2;
    out += text("title", canvas_width / 2, 26, "middle", escape(plot_.title),
                " font-size=\"15\" font-weight=\"bold\"");
    out += text("axis-label x", mid_x, canvas_height - 14, "middle", escape(plot_.x_label),
                " font-size=\"13\"");
    out += text("axis-label y", 18, mid_y, "middle", escape(plot_.y_label),
                " font-size=\"13\" transform=\"rotate(-90 18 " + px(mid_y) + ")\"");
    return out;
  }

  std::string legend(const Legend& l, Point at) const {
    std::string out = "<g class=\"legend\">\n<rect x=\"" + px(at.x) + "\" y=\"" + px(at.y) +
                      "\" width=\"" + px(l.width) + "\" height=\"" + px(l.height) +
                      "\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#bbbbbb\"/>\n";
    for (std::size_t k = 0; k < l.entries.size(); ++k) {
      const Series& s = plot_.series[l.entries[k]];
      const std::string c = colour(l.entries[k]);
      const double y = at.y + 4 + 18.0 * static_cast<double>(k) + 9, x = at.x + 8;
      if (s.y_low)
        out += "<rect x=\"" + px(x) + "\" y=\"" + px(y - 6) + "\" width=\"26\" height=\"12\" fill=\"" +
               c + "\" fill-opacity=\"0.2\"/>\n";
      if (s.line)
        out += line("swatch", x, y, x + 26, y,
                    "stroke=\"" + c + "\" stroke-width=\"2\"" + (s.dashed ? " stroke-dasharray=\"7 4\"" : ""));
      if (s.markers)
        out += "<circle cx=\"" + px(x + 13) + "\" cy=\"" + px(y) + "\" r=\"3\" fill=\"" + c + "\"/>\n";
      out += text("legend-label", x + 32, y + 4, "start", escape(s.label));
    }
    return out + "</g>\n";
  }

 private:
  std::string colour(std::size_t i) const {
    const std::string& c = plot_.series[i].colour;
    return escape(c.empty() ? palette[i % palette.size()] : c);
  }

  std::string bands() {
    std::string out;
    for (std::size_t i = 0; i < plot_.series.size(); ++i)
      for (const Band& b : band_runs(plot_.series[i], plot_.log_x)) {
        std::string points;
        for (std::size_t k = 0; k < b.x.size(); ++k)
          points += px(f_.x(ax_, b.x[k])) + "," + px(f_.y(ay_, b.high[k])) + " ";
        for (std::size_t k = b.x.size(); k-- > 0;)
          points += px(f_.x(ax_, b.x[k])) + "," + px(f_.y(ay_, b.low[k])) + " ";
        points.pop_back();
        out += "<polygon class=\"band\" points=\"" + points + "\" fill=\"" + colour(i) +
               "\" fill-opacity=\"0.2\" stroke=\"none\"/>\n";
        for (std::size_t k = 0; k < b.x.size(); ++k) {  // the band's area, as vertical strokes
          const double x = f_.x(ax_, b.x[k]);
          used_.segment(x, f_.y(ay_, b.low[k]), x, f_.y(ay_, b.high[k]));
          if (k + 1 == b.x.size()) continue;
          const double next = f_.x(ax_, b.x[k + 1]);
          used_.segment(x, f_.y(ay_, b.low[k]), next, f_.y(ay_, b.low[k + 1]));
          used_.segment(x, f_.y(ay_, b.high[k]), next, f_.y(ay_, b.high[k + 1]));
        }
      }
    return out;
  }

  std::string reference_lines(std::string& labels) {
    // A white outline under the glyphs keeps a label readable where a curve runs behind it.
    const std::string halo = " stroke=\"white\" stroke-width=\"3\" paint-order=\"stroke\"";
    std::string out;
    for (const HorizontalLine& h : plot_.hlines) {
      if (!std::isfinite(h.y) || h.y < ay_.lo || h.y > ay_.hi) continue;
      const double y = f_.y(ay_, h.y);
      const std::string c = escape(h.colour.empty() ? reference_grey : h.colour);
      out += line("hline", f_.left, y, f_.right, y,
                  "stroke=\"" + c + "\" stroke-width=\"1.2\" stroke-dasharray=\"2 3\"");
      used_.segment(f_.left, y, f_.right, y);
      if (h.label.empty()) continue;
      const double ty = y - 12 - 5 < f_.top ? y + 15 : y - 5;  // below the line near the top
      labels += text("hline-label", f_.right - 6, ty, "end", escape(h.label),
                     " font-size=\"11\" fill=\"" + c + "\"" + halo);
      used_.box(f_.right - 6 - text_width(h.label, 11), ty - 11, f_.right - 6, ty + 2);
    }
    for (std::size_t i = 0; i < plot_.vlines.size(); ++i) {
      const VerticalLine& v = plot_.vlines[i];
      if (!usable_x(v.x, plot_.log_x) || v.x < ax_.lo || v.x > ax_.hi) continue;
      const double x = f_.x(ax_, v.x);
      const std::string c = escape(v.colour.empty() ? reference_grey : v.colour);
      out += line("vline", x, f_.top, x, f_.bottom,
                  "stroke=\"" + c + "\" stroke-width=\"1.2\" stroke-dasharray=\"6 3\"");
      used_.segment(x, f_.top, x, f_.bottom);
      if (v.label.empty()) continue;
      // Labels stacked downwards so that neighbouring lines' labels do not print over each other.
      const double w = text_width(v.label, 11), ty = f_.top + 14 + 14.0 * static_cast<double>(i);
      const bool right_side = x + 5 + w <= f_.right;
      labels += text("vline-label", right_side ? x + 5 : x - 5, ty, right_side ? "start" : "end",
                     escape(v.label), " font-size=\"11\" fill=\"" + c + "\"" + halo);
      used_.box(right_side ? x + 5 : x - 5 - w, ty - 11, right_side ? x + 5 + w : x - 5, ty + 2);
    }
    return out;
  }

  std::string error_bars(const Series& s, std::size_t i) const {
    std::string out;
    const double lo = std::min(ay_.lo, ay_.hi), hi = std::max(ay_.lo, ay_.hi);
    for (std::size_t k = 0; k < s.y_error.size() && k < s.x.size(); ++k) {
      const double x = s.x[k], y = s.y[k], e = s.y_error[k];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(e) || (plot_.log_x && x <= 0))
        continue;
      const double px_x = f_.x(ax_, x);
      out += line("errorbar", px_x, f_.y(ay_, std::clamp(y - e, lo, hi)), px_x,
                  f_.y(ay_, std::clamp(y + e, lo, hi)),
                  "stroke=\"" + colour(i) + "\" stroke-width=\"1.5\"");
    }
    return out;
  }

  std::string curves() {
    std::string paths, markers, labels;
    for (std::size_t i = 0; i < plot_.series.size(); ++i) {
      const Series& s = plot_.series[i];
      std::string d;
      for (const auto& run : runs(s.x, s.y, plot_.log_x))
        for (std::size_t k = 0; k < run.size(); ++k) {
          const double x = f_.x(ax_, run[k].x), y = f_.y(ay_, run[k].y);
          used_.mark(x, y);
          if (s.line) {
            d += (k == 0 ? (d.empty() ? "M" : " M") : " L") + px(x) + " " + px(y);
            if (k > 0) used_.segment(f_.x(ax_, run[k - 1].x), f_.y(ay_, run[k - 1].y), x, y);
          }
          if (s.markers)
            markers += "<circle class=\"marker\" cx=\"" + px(x) + "\" cy=\"" + px(y) +
                       "\" r=\"3\" fill=\"" + colour(i) + "\"/>\n";
        }
      labels += point_labels(s);
      markers += error_bars(s, i);
      // One path per series even when it has no drawable point (an empty d draws nothing).
      paths += "<path class=\"curve\" d=\"" + d + "\" fill=\"none\" stroke=\"" + colour(i) +
               "\" stroke-width=\"2\" stroke-linejoin=\"round\" stroke-linecap=\"round\"" +
               (s.dashed ? " stroke-dasharray=\"7 4\"" : "") + "/>\n";
    }
    return paths + markers + labels;
  }

  // Beside each labelled point, right of it unless that runs past the frame.
  std::string point_labels(const Series& s) {
    std::string out;
    const std::string halo = " font-size=\"10\" fill=\"#333333\" stroke=\"white\" "
                             "stroke-width=\"3\" paint-order=\"stroke\"";
    for (std::size_t k = 0; k < s.point_labels.size() && k < s.x.size(); ++k) {
      if (s.point_labels[k].empty() || !usable_x(s.x[k], plot_.log_x) || !std::isfinite(s.y[k]))
        continue;
      const double x = f_.x(ax_, s.x[k]), y = f_.y(ay_, s.y[k]);
      const double w = text_width(s.point_labels[k], 10);
      const bool right_side = x + 6 + w <= f_.right;
      const double tx = right_side ? x + 6 : x - 6;
      out += text("point-label", tx, y - 4, right_side ? "start" : "end",
                  escape(s.point_labels[k]), halo);
      used_.box(right_side ? tx : tx - w, y - 14, right_side ? tx + w : tx, y - 2);
    }
    return out;
  }

  const Plot& plot_;
  const Axis& ax_;
  const Axis& ay_;
  Frame f_;
  Occupancy used_;
};

}  // namespace

std::string render_svg(const Plot& plot) {
  for (std::size_t i = 0; i < plot.series.size(); ++i) check_series(plot.series[i], i);
  check_limit(plot.x_min, "x_min", plot.log_x);
  check_limit(plot.x_max, "x_max", plot.log_x);
  check_limit(plot.y_min, "y_min", false);
  check_limit(plot.y_max, "y_max", false);

  Extent xs, ys;
  for (const Series& s : plot.series) {
    for (const auto& run : runs(s.x, s.y, plot.log_x))
      for (const Point& p : run) xs.add(p.x), ys.add(p.y);
    for (const Band& b : band_runs(s, plot.log_x))
      for (std::size_t i = 0; i < b.x.size(); ++i) xs.add(b.x[i]), ys.add(b.low[i]), ys.add(b.high[i]);
  }
  if (xs.empty()) return no_data(plot);
  for (const HorizontalLine& h : plot.hlines)
    if (std::isfinite(h.y)) ys.add(h.y);
  for (const VerticalLine& v : plot.vlines)
    if (usable_x(v.x, plot.log_x)) xs.add(v.x);

  const Axis ax = plot.log_x ? log_axis(xs, plot.x_min, plot.x_max)
                             : linear_axis(xs, plot.x_min, plot.x_max, false, 7);
  const Axis ay = linear_axis(ys, plot.y_min, plot.y_max, true, 6);
  double widest_tick = 0.0;
  for (const double t : ay.ticks) widest_tick = std::max(widest_tick, text_width(linear_label(t, ay)));
  Frame frame;
  frame.left = 30.0 + widest_tick + 10.0;  // room for the rotated y label and the tick labels
  frame.right = canvas_width - 24.0;
  const Legend legend = legend_of(plot);

  Drawing drawing(plot, ax, ay, frame);
  std::string area = drawing.plot_area();
  std::string out = svg_open(plot.title);
  if (legend.entries.empty()) return out + area + drawing.axes() + "</svg>\n";
  if (const auto spot = drawing.free_spot(legend))
    return out + area + drawing.axes() + drawing.legend(legend, *spot) + "</svg>\n";
  // No free spot inside: narrow the plot area and put the legend in the right margin.
  frame.right = canvas_width - 24.0 - legend.width - 12.0;
  Drawing narrow(plot, ax, ay, frame);
  area = narrow.plot_area();
  return out + area + narrow.axes() + narrow.legend(legend, {frame.right + 12.0, frame.top}) +
         "</svg>\n";
}

void write_svg(const std::string& path, const Plot& plot) {
  cli::write_file_atomically(path, render_svg(plot));
}

}  // namespace scaleup::report
