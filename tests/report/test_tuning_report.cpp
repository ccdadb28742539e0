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

TEST_CASE("tuning step plots follow the tuned runs and clip a diverging start with a note",
          "[report][tuning][figure]") {
  const auto step_run = [](double start_peak) {
    TuningRunResult run;
    StepResponse sr;
    sr.scenario = "paper-strict";
    for (const char* label : {"paper pid", "tuned pid"}) {
      StepTrace tr;
      tr.label = label;
      tr.theta.resize(1);
      tr.theta_bar.resize(1);
      tr.r.resize(1);
      for (int k = 0; k <= 60; ++k) {
        const double t = 0.1 * k, r = t >= 1.0 ? 1.0 : 0.0;
        tr.t.push_back(t);
        tr.r[0].push_back(r);
        tr.theta_bar[0].push_back(r * (1 - std::exp(-(t - 1))));
        // The tuned run follows r with a 10 % overshoot; the start peaks at start_peak.
        tr.theta[0].push_back(label[0] == 't' ? 1.1 * tr.theta_bar[0].back()
                                              : start_peak * tr.theta_bar[0].back());
      }
      sr.traces.push_back(tr);
    }
    run.steps = {sr};
    return run;
  };
  tuning_steps_section(step_run(28.0), capture());
  REQUIRE(captured.count("step-paper-strict-joint1") == 1);
  const Plot& clipped = captured["step-paper-strict-joint1"];
  REQUIRE(clipped.y_max);
  // r, θ̄ and the tuned run span [0, 1.1 (1 − e⁻⁵)] over the 6 s shown: the axis adds 10 %.
  const double hi = 1.1 * (1 - std::exp(-5.0));
  CHECK(*clipped.y_max == Approx(1.1 * hi).epsilon(1e-12));
  CHECK(*clipped.y_min == Approx(-0.1 * hi).epsilon(1e-12));
  CHECK(clipped.series[2].label.find("paper pid, clipped (0…") == 0);
  CHECK(clipped.series[2].label.find("rad)") != std::string::npos);
  // A start within half the range of the others is drawn whole, axis from the data.
  tuning_steps_section(step_run(1.3), capture());
  const Plot& whole = captured["step-paper-strict-joint1"];
  CHECK_FALSE(whole.y_max);
  CHECK(whole.series[2].label == "paper pid");
}

TEST_CASE("requirements table: a start run that did not complete says so instead of a blank",
          "[report][tuning]") {
  TuningRunResult run;  // default problem: the default requirements (non-empty)
  REQUIRE_FALSE(run.problem.requirements.empty());
  VariantOutcome tuned;
  tuned.scenario = "paper-strict";
  tuned.variant = "nominal";
  tuned.ok = true;
  tuned.checks.push_back({"sink <= 0.6 rad", 0, 0.415, 0.6019, 0.187});
  VariantOutcome start = tuned;
  start.ok = false;
  start.failure = "simulation diverged at t = 1.2 s";
  start.checks.clear();
  run.main.tuned_outcomes = {tuned};
  run.main.paper_outcomes = {start};
  const std::string md = tuning_requirements_section(run);
  CHECK(md.find("no value: the run did not complete") != std::string::npos);
  CHECK(md.find("| 0.415 |") != std::string::npos);
}
