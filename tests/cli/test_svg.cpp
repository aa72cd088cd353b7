// The report's SVG writer: well-formed XML, one path per curve, never NaN, decades on log axes,
// escaped text, scatter series. The XML check is cli/svg_xml.hpp.
#include <catch2/catch.hpp>

#include "cli/svg_xml.hpp"
#include "svg_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace scaleup::report;
using namespace scaleup::testing::svg;

namespace {

// An RSD-against-revolutions plot as `scaleup verify` draws it: two scales with replicate bands,
// the 0.1 criterion and the end of spray.
Plot rsd_plot() {
  Plot p;
  p.title = "RSD against revolutions";
  p.x_label = "Drum revolutions (-)";
  p.y_label = "RSD of liquid content (-)";
  for (int scale = 0; scale < 2; ++scale) {
    Series s;
    s.label = scale == 0 ? "lab, D = 0.2 m" : "plant, D = 0.4 m";
    s.y_low.emplace();
    s.y_high.emplace();
    for (int i = 0; i <= 80; ++i) {
      const double r = i, rsd = 1.6 * std::exp(-r / (14.0 + 2.0 * scale)) + 0.06;
      s.x.push_back(r);
      s.y.push_back(rsd);
      s.y_low->push_back(rsd * 0.9);
      s.y_high->push_back(rsd * 1.1);
    }
    p.series.push_back(s);
  }
  Series dashed;
  dashed.label = "experiment (Fig. 9)";
  dashed.dashed = true;
  dashed.markers = true;
  dashed.x = {10, 25, 40, 55, 70};
  dashed.y = {0.8, 0.35, 0.15, 0.1, 0.08};
  p.series.push_back(dashed);
  p.hlines.push_back({0.1, "RSD = 0.1 criterion", ""});
  p.vlines.push_back({73.0, "end of spray", ""});
  return p;
}

}  // namespace

TEST_CASE("svg: An RSD plot is well-formed XML with one curve path per series", "[svg]") {
  const std::string svg = render_svg(rsd_plot());
  const std::vector<Element> doc = parse(svg);
  REQUIRE(doc.front().name == "svg");
  CHECK(doc.front().attribute("viewBox") == "0 0 720 480");
  CHECK(doc.front().attribute("xmlns") == "http://www.w3.org/2000/svg");

  // Every <path> is a curve, and there is one per series.
  CHECK(with(doc, "path").size() == 3);
  CHECK(with(doc, "path", "curve").size() == 3);
  CHECK(with(doc, "polygon", "band").size() == 2);
  CHECK(with(doc, "circle", "marker").size() == 5);
  CHECK(with(doc, "line", "hline").size() == 1);
  CHECK(with(doc, "line", "vline").size() == 1);
  // The palette gives each series its own colour, and the dashed one is dashed.
  const auto curves = with(doc, "path", "curve");
  CHECK(curves[0].attribute("stroke") != curves[1].attribute("stroke"));
  CHECK(curves[2].attribute("stroke-dasharray") != "");

  CHECK(svg.find("Drum revolutions (-)") != std::string::npos);
  CHECK(svg.find("RSD = 0.1 criterion") != std::string::npos);
  CHECK(svg.find("end of spray") != std::string::npos);
  const std::string lowered = lower(svg);
  CHECK(lowered.find("nan") == std::string::npos);
  CHECK(lowered.find("inf") == std::string::npos);
}

TEST_CASE("svg: The legend sits where no curve passes", "[svg]") {
  const std::vector<Element> doc = parse(render_svg(rsd_plot()));
  const auto legend_boxes = with(doc, "rect");
  // The legend's frame is the rect with a grey stroke and white fill inside <g class="legend">;
  // it is the only rect with fill-opacity 0.9.
  const auto box = std::find_if(legend_boxes.begin(), legend_boxes.end(),
                                [](const Element& e) { return e.attribute("fill-opacity") == "0.9"; });
  REQUIRE(box != legend_boxes.end());
  const double x0 = std::stod(box->attribute("x")), y0 = std::stod(box->attribute("y"));
  const double x1 = x0 + std::stod(box->attribute("width")), y1 = y0 + std::stod(box->attribute("height"));
  for (const Element& curve : with(doc, "path", "curve"))
    for (const auto& [x, y] : vertices(curve.attribute("d")))
      CHECK_FALSE((x >= x0 && x <= x1 && y >= y0 && y <= y1));
}

TEST_CASE("svg: Non-finite points are skipped and break the line", "[svg]") {
  Plot p;
  p.title = "gaps";
  Series s;
  s.label = "with gaps";
  s.x = {0, 1, 2, 3, 4, 5, NAN};
  s.y = {1, 2, NAN, 4, INFINITY, 6, 7};
  s.y_low = std::vector<double>{0.5, 1.5, 2.5, NAN, 3.5, 5.5, 6.5};
  s.y_high = std::vector<double>{1.5, 2.5, 3.5, 4.5, -INFINITY, 6.5, 7.5};
  Series empty;  // nothing drawable, but it still has its one path
  empty.label = "nothing drawable";
  empty.x = {NAN, 1};
  empty.y = {1, NAN};
  p.series = {s, empty};
  const std::string svg = render_svg(p);
  const std::vector<Element> doc = parse(svg);
  const auto curves = with(doc, "path", "curve");
  REQUIRE(curves.size() == 2);
  const std::string d = curves[0].attribute("d");
  // Runs {0, 1}, {3}, {5}: three moves, one line segment.
  CHECK(std::count(d.begin(), d.end(), 'M') == 3);
  CHECK(std::count(d.begin(), d.end(), 'L') == 1);
  CHECK(curves[1].attribute("d").empty());
  // Band runs {0, 1, 2} and {5}; a lone point has no width to shade, so one polygon.
  CHECK(with(doc, "polygon", "band").size() == 1);
  const std::string lowered = lower(svg);
  CHECK(lowered.find("nan") == std::string::npos);
  CHECK(lowered.find("inf") == std::string::npos);
}

TEST_CASE("svg: A log axis has its labelled ticks at equally spaced decades", "[svg]") {
  // Section 5.2's sweep: 1 to 50 rpm in a D = 0.2 m slice is Fr = 1.1e-4 to 0.28.
  Plot p;
  p.title = "RSD at end of spray against Fr";
  p.x_label = "Froude number Fr = \u03a9\u00b2D/2g (-)";
  p.y_label = "RSD (-)";
  p.log_x = true;
  Series s;
  s.label = "DEM";
  s.markers = true;
  for (const double rpm : {1.0, 5.0, 10.0, 15.0, 20.0, 25.0, 50.0}) {
    const double omega = rpm * 2 * std::numbers::pi / 60;
    s.x.push_back(omega * omega * 0.2 / (2 * 9.81));
    s.y.push_back(0.1 + 0.02 * std::pow(std::log10(s.x.back() / 0.009), 2));
  }
  s.x.push_back(0.0);  // not drawable on a log axis: skipped, not an error
  s.y.push_back(0.5);
  p.series.push_back(s);
  const std::string svg = render_svg(p);
  const std::vector<Element> doc = parse(svg);
  const auto ticks = with(doc, "text", "tick x");
  std::vector<double> values, positions;
  for (const Element& t : ticks) {
    values.push_back(std::stod(t.attribute("data-value")));
    positions.push_back(std::stod(t.attribute("x")));
  }
  REQUIRE(values.size() == 5);
  for (std::size_t i = 0; i < values.size(); ++i) {
    CHECK(values[i] == Approx(std::pow(10.0, -4.0 + i)).epsilon(1e-12));
    CHECK(ticks[i].text.substr(0, 2) == "10");  // 10 with the exponent raised
  }
  // Equal decades: positions are printed to 0.01 px, so spacings agree to 0.02 px.
  for (std::size_t i = 2; i < positions.size(); ++i)
    CHECK(positions[i] - positions[i - 1] == Approx(positions[1] - positions[0]).margin(0.02));
  CHECK(with(doc, "path", "curve").size() == 1);
  CHECK(with(doc, "circle", "marker").size() == 7);
}

TEST_CASE("svg: Linear ticks are 1-2-5 steps", "[svg]") {
  const std::vector<double> unit = nice_ticks(0.0, 1.0, 6);
  REQUIRE(unit.size() == 6);
  for (std::size_t i = 0; i < unit.size(); ++i) CHECK(unit[i] == Approx(0.2 * i).margin(1e-15));
  const std::vector<double> revolutions = nice_ticks(0.0, 85.0, 6);
  CHECK(revolutions == std::vector<double>{0, 20, 40, 60, 80});
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{0, 1}, {0.013, 0.27}, {-3, 1234}, {1e-6, 5e-6}}) {
    const auto t = nice_ticks(lo, hi, 6);
    REQUIRE(t.size() >= 3);
    const double step = t[1] - t[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    CHECK((mantissa == Approx(1) || mantissa == Approx(2) || mantissa == Approx(5)));
    CHECK(t.front() >= lo - 1e-12);
    CHECK(t.back() <= hi + 1e-12);
  }
  CHECK(nice_ticks(1.0, 1.0).empty());
  CHECK(nice_ticks(0.0, NAN).empty());
}

TEST_CASE("svg: Labels are escaped", "[svg]") {
  Plot p = rsd_plot();
  p.title = "A <&> \"title\"";
  p.x_label = "x < 1 & y > 2";
  p.series[0].label = "<lab & 'plant'>";
  p.series[0].colour = "#123456\"/><bad";
  p.hlines[0].label = "RSD <= 0.1";
  const std::string svg = render_svg(p);
  CHECK(svg.find("<&>") == std::string::npos);
  CHECK(svg.find("<lab") == std::string::npos);
  CHECK(svg.find("<bad") == std::string::npos);
  const std::vector<Element> doc = parse(svg);  // throws if an '&' or '<' got through
  const auto has_text = [&](const std::string& cls, const std::string& expected) {
    return std::any_of(doc.begin(), doc.end(), [&](const Element& e) {
      return e.attribute("class") == cls && e.text == expected;
    });
  };
  CHECK(has_text("title", "A <&> \"title\""));
  CHECK(has_text("axis-label x", "x < 1 & y > 2"));
  CHECK(has_text("legend-label", "<lab & 'plant'>"));
  CHECK(has_text("hline-label", "RSD <= 0.1"));
  CHECK(with(doc, "title").front().text == "A <&> \"title\"");
}

TEST_CASE("svg: A plot without data is a valid SVG that says so", "[svg]") {
  Plot none;
  none.title = "nothing & nobody";
  const std::vector<Element> doc = parse(render_svg(none));
  CHECK(doc.front().name == "svg");
  CHECK(with(doc, "path").empty());
  CHECK(std::any_of(doc.begin(), doc.end(), [](const Element& e) { return e.text == "no data"; }));

  Plot only_nan;
  Series s;
  s.x = {NAN, INFINITY};
  s.y = {1, 2};
  only_nan.series.push_back(s);
  const std::string svg = render_svg(only_nan);
  CHECK(svg.find("no data") != std::string::npos);
  CHECK(lower(svg).find("nan") == std::string::npos);
  parse(svg);
}

TEST_CASE("svg: Bad series lengths and limits are refused", "[svg]") {
  Plot p;
  Series s;
  s.x = {1, 2, 3};
  s.y = {1, 2};
  p.series.push_back(s);
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);
  p.series[0].y = {1, 2, 3};
  p.series[0].y_low = std::vector<double>{1, 2, 3};
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);  // a band needs both edges
  p.series[0].y_high = std::vector<double>{1, 2};
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);
  p.series[0].y_high = std::vector<double>{2, 3, 4};
  CHECK_NOTHROW(render_svg(p));
  p.y_min = 5;
  p.y_max = 1;
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);
  p.y_max.reset();
  p.y_min.reset();
  p.log_x = true;
  p.x_min = 0.0;
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);
}

TEST_CASE("svg: write_svg writes the rendered file in one piece", "[svg]") {
  const auto dir = std::filesystem::temp_directory_path() / "scaleup_test_svg";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "rsd.svg").string();
  const Plot p = rsd_plot();
  write_svg(path, p);
  std::ifstream in(path, std::ios::binary);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(written == render_svg(p));
  CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 1);
  std::filesystem::remove_all(dir);
}

TEST_CASE("svg: A scatter series has markers and labels, and its one path stays empty", "[svg]") {
  Plot p;
  p.title = "error against wall time";
  p.log_x = true;
  Series points;
  points.label = "knob";
  points.line = false;
  points.markers = true;
  points.x = {3, 30, 300};
  points.y = {0.2, 0.05, 0.0};
  points.point_labels = {"0.1", "", "ref & co"};
  Series front;
  front.label = "front";
  front.dashed = true;
  front.x = {3, 300};
  front.y = {0.2, 0.0};
  p.series = {points, front};
  p.hlines.push_back({0.03, "noise floor", ""});
  const std::vector<Element> doc = parse(render_svg(p));
  const auto paths = with(doc, "path", "curve");
  REQUIRE(paths.size() == 2);
  CHECK(paths[0].attribute("d").empty());
  CHECK(vertices(paths[1].attribute("d")).size() == 2);
  CHECK(with(doc, "circle", "marker").size() == 3);
  const auto labels = with(doc, "text", "point-label");
  REQUIRE(labels.size() == 2);  // the empty label is not drawn
  CHECK(labels[1].text == "ref & co");
  CHECK(with(doc, "line", "hline").size() == 1);
  points.point_labels.push_back("x");
  points.point_labels.push_back("one too many");
  p.series = {points};
  CHECK_THROWS_AS(render_svg(p), std::invalid_argument);
}
