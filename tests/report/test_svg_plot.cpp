#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>

#include "ermcsi/report/markdown.h"
#include "ermcsi/report/svg_plot.h"

using namespace ermcsi;

namespace {
size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}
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
  CHECK(svg.find("1e-2") != std::string::npos);
  CHECK(svg.find("1e2") != std::string::npos);
  CHECK(count(svg, "<path ") == 1);
}

TEST_CASE("markdown helpers format tables and numbers", "[report][markdown]") {
  CHECK(markdown_table({"a", "b"}, {{"1", "x|y"}, {"2"}}) ==
        "| a | b |\n|---|---|\n| 1 | x\\|y |\n| 2 |  |\n");
  CHECK(fmt_sig(1234567.0, 3) == "1.23e+06");
  CHECK(fmt_sig(std::nan("")) == "n/a");
  CHECK(fmt_sig(-INFINITY) == "-inf");
  CHECK(fmt_sig(0.5) == "0.5");
  CHECK(relative_link("reports/paper/filters.md", "reports/paper/figures/a.svg") == "figures/a.svg");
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
