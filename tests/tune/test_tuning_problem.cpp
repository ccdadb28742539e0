// The Er-MCSI tuning problem: stability pre-check against the exact OSP verifier, problem
// validation, and short tuning runs on truncated paper scenarios.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>

#include "ermcsi/tune/optimizer.h"
#include "ermcsi/tune/tuning_problem.h"
#include "ermcsi/tune/tuning_run.h"

using namespace ermcsi;

namespace {
TuningProblem short_problem(double duration = 1.5) {
  TuningProblem p = TuningProblem::paper_default(ControllerKind::kType1);
  p.scenarios = {TuningScenario{"paper-strict", duration, {}, Aggregation::kMean, 1.0},
                 TuningScenario{"paper-normal", duration, {}, Aggregation::kMean, 1.0}};
  return p;
}
}  // namespace

TEST_CASE("stability pre-check: the paper's type 1 passes, type 2's G_P never does", "[tune]") {
  const auto t1 = check_stability(ControllerSpec::paper(ControllerKind::kType1), false);
  INFO(t1.reason);
  CHECK(t1.ok);
  CHECK(t1.gp_osp);
  CHECK(t1.kf_path_osp);
  const auto t2 = check_stability(ControllerSpec::paper(ControllerKind::kType2), false);
  CHECK_FALSE(t2.ok);
  CHECK_FALSE(t2.gp_osp);
  CHECK(t2.gp_structurally_impossible);
  CHECK_THAT(t2.reason, Catch::Contains("G_P is not OSP"));
  const auto t2w = check_stability(ControllerSpec::paper(ControllerKind::kType2), true);
  CHECK(t2w.ok);
  CHECK(t2w.waived);
  // d <= 0.5 makes Q indefinite (section IV-C): rejected before any OSP question.
  auto spec = ControllerSpec::paper(ControllerKind::kType1);
  spec.d = 0.5;
  CHECK_FALSE(check_stability(spec, true).ok);
  CHECK_THAT(check_stability(spec, false).reason, Catch::Contains("d > 0.5"));
  spec.d = 1.0;
  spec.filters.eps0 = 0.0;
  CHECK_FALSE(check_stability(spec, true).ok);
  // PID has no adaptive law: nothing to check.
  CHECK(check_stability(ControllerSpec::paper(ControllerKind::kPid), false).ok);
}

TEST_CASE("type 2 without --waive-osp stops up front with the reason", "[tune]") {
  auto p = short_problem();
  p.controller = ControllerKind::kType2;
  p.base = ControllerSpec::paper(ControllerKind::kType2);
  p.parameters = {*default_parameter(ControllerKind::kType2, "alpha", p.base)};
  const Status st = precheck_problem(p);
  REQUIRE_FALSE(st.ok());
  CHECK(st.code() == ErrorCode::kNumericalFailure);
  CHECK_THAT(st.message(), Catch::Contains("--waive-osp") && Catch::Contains("G_P is not OSP"));
  p.waive_osp = true;
  CHECK(precheck_problem(p).ok());
}

TEST_CASE("tuning problems refuse bad configurations with one-line messages", "[tune]") {
  auto base = short_problem();
  SECTION("unknown parameter") {
    auto e = default_parameter(ControllerKind::kType1, "zeta", base.base);
    REQUIRE_FALSE(e.ok());
    CHECK_THAT(e.message(), Catch::Contains("unknown parameter 'zeta'") && Catch::Contains("alpha"));
    CHECK_FALSE(default_parameter(ControllerKind::kType1, "gamma", base.base).ok());
  }
  SECTION("inverted bounds") {
    base.parameters[2].lower = 1.8;
    base.parameters[2].upper = 0.9;
    CHECK_THAT(base.Validate().message(), Catch::Contains("d.upper"));
  }
  SECTION("start outside the bounds") {
    base.parameters[0].start = 1e10;
    CHECK_THAT(base.Validate().message(), Catch::Contains("alpha.start: value 10000000000 is outside"));
  }
  SECTION("d bound at 0.5") {
    base.parameters[2].lower = 0.5;
    CHECK_THAT(base.Validate().message(), Catch::Contains("d.lower"));
  }
  SECTION("empty scenario set") {
    base.scenarios.clear();
    CHECK_THAT(base.Validate().message(), Catch::Contains("scenario set is empty"));
  }
  SECTION("unknown scenario") {
    base.scenarios[0].scenario = "paper-strikt";
    CHECK_FALSE(base.Validate().ok());
  }
  SECTION("zero weights") {
    base.weights.iae = 0;
    CHECK_THAT(base.Validate().message(), Catch::Contains("every weight is 0"));
  }
}

TEST_CASE("the cost of the reference parameters is exactly 1 on every variant", "[tune]") {
  auto p = short_problem(1.0);
  auto obj = TuningObjective::create(p, 2);
  REQUIRE(obj.ok());
  double cost = 0;
  const auto outcomes = (*obj)->evaluate_spec(ControllerSpec::paper(ControllerKind::kType1), 1, &cost);
  // Same simulation as the normaliser, so each IAE ratio is 1 to rounding.
  CHECK(cost == Approx(1.0).epsilon(1e-12));
  for (const auto& o : outcomes) CHECK(o.cost == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("a short type-1 run improves a bad start, rejects the non-OSP region, and is "
          "thread-count independent", "[tune][long]") {
  auto p = short_problem(1.5);
  // A deliberately bad start (d at its upper bound, α/β = 0.05) and an α range reaching past
  // β·ε0, where (1/(q+ε0))G_F stops being OSP, so the global stage meets rejected points.
  p.parameters = {{"alpha", 1e3, 1e11, 5e7, ParameterScale::kLog},
                  {"d", 0.55, 2.0, 2.0, ParameterScale::kLinear}};
  p.base.filters.beta = 1e9;
  TuningRunOptions ro;
  ro.pid_baseline = false;
  ro.validation.clear();
  ro.step_scenarios.clear();
  ro.optimizer.max_evals = 14;
  ro.optimizer.refine = RefineMethod::kNone;
  auto run = [&](int threads) {
    ro.optimizer.threads = threads;
    auto r = run_tuning(p, ro);
    INFO((r.ok() ? std::string() : r.message()));
    REQUIRE(r.ok());
    return *r;
  };
  const auto a = run(1);
  const auto b = run(2);
  const auto& oa = a.main.optimization;
  INFO(oa.FullReport());
  CHECK(oa.found_feasible);
  CHECK(oa.best_eval.cost < oa.start_eval.cost);
  CHECK(oa.rejected > 0);
  CHECK(oa.evaluations <= 14);
  CHECK(a.main.tuned_cost == Approx(oa.best_eval.cost).epsilon(1e-12));
  CHECK(a.main.tuned_stability.ok);
  REQUIRE(b.main.optimization.trace.size() == oa.trace.size());
  for (std::size_t i = 0; i < oa.trace.size(); ++i)
    CHECK(b.main.optimization.trace[i].cost == oa.trace[i].cost);
  CHECK(b.main.optimization.best_x == oa.best_x);
}

TEST_CASE("parameter probes: J one step either side of the tuned point, clamped at the bounds",
          "[tune]") {
  auto p = short_problem(0.8);
  // β starts at its upper bound, so its upward probe is clamped; α and d can move both ways.
  p.parameters = {{"alpha", 1e3, 1e9, 1e7, ParameterScale::kLog},
                  {"beta", 1e5, 1e9, 1e9, ParameterScale::kLog},
                  {"d", 0.55, 2.0, 1.0, ParameterScale::kLinear}};
  TuningRunOptions ro;
  ro.pid_baseline = false;
  ro.validation.clear();
  ro.step_scenarios.clear();
  ro.optimizer.max_evals = 3;
  ro.optimizer.local = LocalAlgorithm::kNone;
  ro.optimizer.refine = RefineMethod::kNone;
  ro.optimizer.threads = 2;
  auto r = run_tuning(p, ro);
  INFO((r.ok() ? std::string() : r.message()));
  REQUIRE(r.ok());
  const TunedController& tc = r->main;
  REQUIRE(tc.probes.size() == 3);
  for (const ParameterProbe& pr : tc.probes) {
    INFO(pr.name << ": " << pr.minus << " -> " << pr.cost_minus << " (" << pr.note_minus << "), "
                 << pr.plus << " -> " << pr.cost_plus << " (" << pr.note_plus << ")");
    CHECK(pr.minus <= pr.tuned);
    CHECK(pr.plus >= pr.tuned);
    // A probe either has a cost or says why not.
    CHECK((std::isfinite(pr.cost_minus) || !pr.note_minus.empty()));
    CHECK((std::isfinite(pr.cost_plus) || !pr.note_plus.empty()));
  }
  const ParameterProbe& beta = tc.probes[1];
  if (beta.tuned == 1e9) {  // still at the bound after the tiny run: the clamped side is J itself
    CHECK(beta.plus == 1e9);
    CHECK(beta.note_plus == "at the bound");
    CHECK(beta.cost_plus == tc.tuned_cost);
  }
  // Moving d by 5 % of [0.55, 2] changes this cost measurably (the model's damping).
  const ParameterProbe& d = tc.probes[2];
  CHECK(std::abs(d.cost_minus / tc.tuned_cost - 1.0) > 1e-4);
  ro.probe_step = 0.6;
  CHECK(!run_tuning(p, ro).ok());
}
