// The tuning report's figures on hand-made results (no tuning): the cost plot shows every call
// from call 0, those without a finite cost in a row above the data, on a log axis when the costs
// span more than a decade; the step plots scale to the tuned runs and clip a diverging start.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

#include "report/tuning_report_sections.h"

using namespace ermcsi;

namespace {

std::map<std::string, Plot> captured;

FigureSink capture() {
  captured.clear();
  return [](const std::string& name, const Plot& p) {
    captured[name] = p;
    return name + ".svg";
  };
}

// Calls 0-2 fail (start point included), then costs `first`, …, falling to `last` at call 9.
TuningRunResult cost_run(double first, double last) {
  TuningRunResult run;
  auto& o = run.main.optimization;
  o.stages.resize(2);
  o.stages[0].name = "start";
  o.stages[0].evaluations = 1;
  o.stages[1].name = "global";
  o.stages[1].evaluations = 9;
  double best = INFINITY;
  for (long i = 0; i < 10; ++i) {
    TraceEntry t;
    t.index = i;
    t.stage = i == 0 ? 0 : 1;
    t.status = i < 3 ? EvalStatus::kInfeasible : EvalStatus::kOk;
    t.cost = i < 3 ? INFINITY : first * std::pow(last / first, (i - 3) / 6.0);
    best = std::min(best, t.cost);
    t.best = best;
    o.trace.push_back(t);
  }
  return run;
}

}  // namespace

TEST_CASE("tuning cost plot: from call 0, failed calls above the data, log axis past a decade",
          "[report][tuning][figure]") {
  tuning_optimizer_section(cost_run(1.5, 0.9), capture());
  REQUIRE(captured.count("cost-type1") == 1);
  const Plot& lin = captured["cost-type1"];
  CHECK_FALSE(lin.log_y);  // 0.9 … 1.5 spans less than a decade
  REQUIRE(lin.x_min);
  CHECK(*lin.x_min <= 0.0);  // call 0 is on the axis although its cost is +inf
  REQUIRE(lin.series.size() == 3);
  const PlotSeries& failed = lin.series[2];
  CHECK(failed.label.find("no finite cost") == 0);
  CHECK(failed.x == std::vector<double>{0, 1, 2});
  REQUIRE(lin.hlines.size() == 1);
  for (double y : failed.y) {  // above the separating line, below the top of the axis
    CHECK(y > lin.hlines[0]);
    CHECK(y < *lin.y_max);
  }
  CHECK(lin.hlines[0] > 1.5);  // every finite cost lies under the line

  tuning_optimizer_section(cost_run(300.0, 0.9), capture());
  const Plot& log = captured["cost-type1"];
  CHECK(log.log_y);  // 0.9 … 300: more than a decade
  CHECK(*log.y_min < 0.9);
  CHECK(log.series[2].y.front() > 300.0);
}

