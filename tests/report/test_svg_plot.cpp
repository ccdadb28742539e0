#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "ermcsi/report/markdown.h"
#include "ermcsi/report/svg_plot.h"
#include "support/text_count.h"

using namespace ermcsi;

namespace {
using ermcsi_test::count;
}  // namespace

TEST_CASE("render_svg is deterministic, escapes text and never prints nan", "[report][svg]") {
  Plot plot;
  plot.title = "θ <joint 1> & 2";
  plot.x_label = "t [s]";
  PlotSeries s;
  s.label = "theta";
  s.x = {0, 1, 2, 3};
  s.y = {0, 1, std::nan(""), 2};
  plot.series.push_back(s);
  plot.circles.push_back({1.0, 0.0, 0.5, "#d62728", "OSP disk"});
  const std::string a = render_svg(plot);
  CHECK(a == render_svg(plot));
  CHECK(a.find("&lt;joint 1&gt; &amp; 2") != std::string::npos);
  CHECK(a.find("nan") == std::string::npos);
  // The NaN splits the polyline into two paths.
  CHECK(count(a, "<path ") == 2);
  CHECK(count(a, "<ellipse ") == 1);
  CHECK(a.rfind("<svg ", 0) == 0);
}

TEST_CASE("render_svg decimates long monotone series to the visible envelope", "[report][svg]") {
  Plot plot;
  PlotSeries s;
  for (int i = 0; i < 200000; ++i) {
    s.x.push_back(i * 1e-4);
    s.y.push_back(i % 2 == 0 ? 1.0 : -1.0);  // chattering: envelope must survive
  }
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  CHECK(svg.size() < 200000);
  // Both extremes of the envelope are still drawn. y spans [-1, 1] padded by 4 % to
  // [-1.08, 1.08], mapped onto pixel rows 312 (bottom) .. 30 (top): y = 1 -> 40.44, y = -1 -> 301.56.
  CHECK(svg.find(" 40.44") != std::string::npos);
  CHECK(svg.find(" 301.56") != std::string::npos);
}

TEST_CASE("log axes skip non-positive values", "[report][svg]") {
  Plot plot;
  plot.log_x = true;
  PlotSeries s;
  s.x = {0.0, 1e-2, 1.0, 1e2};
  s.y = {1, 2, 3, 4};
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  // Decades within 1e-3 .. 1e4 are labelled as plain numbers.
  CHECK(svg.find(">0.01<") != std::string::npos);
  CHECK(svg.find(">100<") != std::string::npos);
  CHECK(count(svg, "<path ") == 1);
}

TEST_CASE("markdown helpers format tables and numbers", "[report][markdown]") {
  CHECK(markdown_table({"a", "b"}, {{"1", "x|y"}, {"2"}}) ==
        "| a | b |\n|---|---|\n| 1 | x\\|y |\n| 2 |  |\n");
  CHECK(fmt_sig(1234567.0, 3) == "1.23e+06");
  CHECK(fmt_sig(std::nan("")) == "n/a");
  CHECK(fmt_sig(-INFINITY) == "-inf");
  CHECK(fmt_sig(0.5) == "0.5");
  CHECK(relative_link("reports/paper/filters-type2.md", "reports/paper/figures/a.svg") == "figures/a.svg");
}

TEST_CASE("render_svg clips lines to the plot area", "[report][svg]") {
  Plot plot;
  plot.y_min = -1;
  plot.y_max = 1;
  PlotSeries s;
  s.x = {0, 1, 2, 3};
  s.y = {0, 1e12, 0, 0.5};  // a spike a trillion plot-heights tall
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  // Every coordinate of the drawn paths stays within the SVG canvas (720 x 360).
  size_t pos = 0;
  while ((pos = svg.find("<path d=\"", pos)) != std::string::npos) {
    const size_t end = svg.find('"', pos + 9);
    std::string d = svg.substr(pos + 9, end - pos - 9);
    for (char& c : d)
      if (c == 'M' || c == 'L') c = ' ';
    std::istringstream in(d);
    double v = 0;
    while (in >> v) {
      CHECK(v >= -5.0);
      CHECK(v <= 725.0);
    }
    pos = end;
  }
  // The spike is cut where it leaves the area: two visible pieces, rising and falling.
  CHECK(count(svg, "<path ") == 2);
}

TEST_CASE("log axes label decades readably and add minor grid lines", "[report][svg]") {
  Plot plot;
  plot.log_y = true;
  plot.legend = LegendPlacement::kNone;
  PlotSeries s;
  s.x = {0, 1};
  s.y = {1e-8, 1e-7};  // one decade, outside the plain-number range
  plot.series.push_back(s);
  std::string svg = render_svg(plot);
  CHECK(svg.find(">10⁻⁸<") != std::string::npos);
  CHECK(svg.find(">10⁻⁷<") != std::string::npos);
  // Within two decades 2 and 5 × 10ⁿ are labelled too, 3, 4, 6..9 get unlabelled grid lines.
  CHECK(svg.find(">2×10⁻⁸<") != std::string::npos);
  CHECK(svg.find(">5×10⁻⁸<") != std::string::npos);
  CHECK(count(svg, "stroke=\"#f0f0f0\"") == 6);
  // Twenty decades: every other decade is labelled, no minor lines.
  plot.series[0].y = {1e-10, 1e10};
  svg = render_svg(plot);
  CHECK(svg.find(">10⁻¹⁰<") != std::string::npos);
  CHECK(svg.find(">10¹⁰<") != std::string::npos);
  CHECK(svg.find(">10⁻⁹<") == std::string::npos);
  CHECK(count(svg, "stroke=\"#f0f0f0\"") == 0);
}

TEST_CASE("linear tick labels write exponents as powers of ten", "[report][svg]") {
  Plot plot;
  PlotSeries s;
  s.x = {0, 1};
  s.y = {0, 2e9};
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  CHECK(svg.find(">2×10⁹<") != std::string::npos);
  CHECK(svg.find("e+09") == std::string::npos);
}

namespace {
// The x pixel coordinates of every <path> point.
std::vector<double> path_xs(const std::string& svg) {
  std::vector<double> xs;
  size_t pos = 0;
  while ((pos = svg.find("<path d=\"", pos)) != std::string::npos) {
    const size_t end = svg.find('"', pos + 9);
    std::string d = svg.substr(pos + 9, end - pos - 9);
    for (char& c : d)
      if (c == 'M' || c == 'L') c = ' ';
    std::istringstream in(d);
    double x = 0, y = 0;
    while (in >> x >> y) xs.push_back(x);
    pos = end;
  }
  return xs;
}
}  // namespace

TEST_CASE("an outside legend never overlaps the data area", "[report][svg]") {
  Plot plot;
  PlotSeries s;
  s.label = "a long legend label for joint 1";
  s.x = {0, 1};
  s.y = {0, 1};
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  // The data area ends left of the legend box (at x = 720 − 18 − legend width − 8).
  const double legend_w = 34 + 6.8 * 31;
  const std::vector<double> xs = path_xs(svg);
  REQUIRE(!xs.empty());
  for (double x : xs) CHECK(x <= 720 - 18 - legend_w - 8 + 0.01);
  const size_t rect = svg.find("fill-opacity=\"0.85\"");
  REQUIRE(rect != std::string::npos);
  plot.legend = LegendPlacement::kInsideTopRight;
  double right = 0;
  for (double x : path_xs(render_svg(plot))) right = std::max(right, x);
  CHECK(right > 650);  // inside: the data area spans the whole width
}

TEST_CASE("a zoom panel scales y to the points inside its x limits", "[report][svg]") {
  Plot plot;
  plot.legend = LegendPlacement::kNone;
  plot.x_min = 0;
  plot.x_max = 1;
  PlotSeries s;
  s.x = {0, 1, 2};
  s.y = {0, 1, 1000};  // the point at x = 2 is outside the zoom and must not set the y range
  plot.series.push_back(s);
  const std::string svg = render_svg(plot);
  CHECK(svg.find(">1000<") == std::string::npos);
  CHECK(svg.find(">0.4<") != std::string::npos);
}

TEST_CASE("figures lay panels out in a grid with unique clip paths", "[report][svg]") {
  Figure f;
  f.title = "full run and zoom";
  f.columns = 2;
  Plot a;
  a.width = 500;
  a.height = 300;
  PlotSeries s;
  s.x = {0, 1};
  s.y = {0, 1};
  a.series.push_back(s);
  Plot b = a;
  b.width = 300;
  f.panels = {a, b, a};
  const std::string svg = render_svg(f);
  CHECK(svg == render_svg(f));
  CHECK(svg.find("width=\"800.00\" height=\"626.00\"") != std::string::npos);  // 2 rows + title
  CHECK(svg.find("id=\"plot-area-0\"") != std::string::npos);
  CHECK(svg.find("id=\"plot-area-2\"") != std::string::npos);
  CHECK(svg.find("translate(500.00,26.00)") != std::string::npos);
  CHECK(svg.find("translate(0.00,326.00)") != std::string::npos);
}

TEST_CASE("series styles, bands and markers are drawn", "[report][svg]") {
  Plot plot;
  PlotSeries dotted{"model", {0, 1}, {0, 1}, "#111111", false, false, false, true};
  PlotSeries dashed{"reference", {0, 1}, {1, 0}, "#222222", true};
  plot.series = {dotted, dashed};
  plot.xbands.push_back({0.2, 0.4, "#d62728", "fails", 0.12});
  plot.markers.push_back({0.5, 0.5, "ω = 1 rad/s"});
  const std::string svg = render_svg(plot);
  CHECK(count(svg, "stroke-dasharray=\"1.5,2.5\"") == 2);  // path + legend
  CHECK(count(svg, "stroke-dasharray=\"6,4\"") == 2);      // path + legend
  CHECK(svg.find("fill-opacity=\"0.12\"") != std::string::npos);
  CHECK(svg.find(">ω = 1 rad/s<") != std::string::npos);
  CHECK(svg.find(">fails<") != std::string::npos);
}
