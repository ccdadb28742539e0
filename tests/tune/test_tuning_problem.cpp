// The Er-MCSI tuning problem: stability pre-check against the exact OSP verifier, problem
// validation, and short tuning runs on truncated paper scenarios.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>

#include "ermcsi/tune/optimizer.h"
#include "ermcsi/tune/tuning_problem.h"
#include "ermcsi/tune/tuning_run.h"

#include <fmt/format.h>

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
  p.requirements.clear();  // "no worse than this deliberately bad start" is not the question here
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

TEST_CASE("profiles: the range is where J stays in the band, bounded by a point outside it",
          "[tune]") {
  auto p = short_problem(0.8);
  // β starts at its upper bound, so its profile only walks down; α and d walk both ways.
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
  ro.profile_step = 0.1;
  ro.profile_max_steps = 4;
  auto r = run_tuning(p, ro);
  INFO((r.ok() ? std::string() : r.message()));
  REQUIRE(r.ok());
  const TunedController& tc = r->main;
  REQUIRE(tc.profiles.size() == 3);
  const double band = (1 + ro.profile_tolerance) * tc.tuned_cost;
  for (const ParameterProfile& pr : tc.profiles) {
    INFO(pr.name << " range [" << pr.range_lower << ", " << pr.range_upper << "]");
    REQUIRE(pr.points.size() >= 2);
    for (std::size_t k = 1; k < pr.points.size(); ++k) CHECK(pr.points[k - 1].value < pr.points[k].value);
    CHECK(pr.range_lower <= pr.tuned);
    CHECK(pr.range_upper >= pr.tuned);
    CHECK(pr.recommended >= pr.range_lower);
    CHECK(pr.recommended <= pr.range_upper);
    for (const auto& pt : pr.points) {
      const bool inside = pt.value >= pr.range_lower && pt.value <= pr.range_upper;
      // Inside the range every point is feasible and in the band; a point has a cost or a reason.
      // Outside it, a point exists only because the walk stopped there: out of the band.
      if (inside) CHECK((pt.feasible && pt.cost <= band));
      else CHECK_FALSE((pt.feasible && pt.cost <= band));
      CHECK((std::isfinite(pt.cost) || !pt.note.empty()));
    }
    int outside = 0;
    for (const auto& pt : pr.points) outside += pt.value < pr.range_lower || pt.value > pr.range_upper;
    CHECK(outside <= 2);  // at most the one point that ended each walk
  }
  const ParameterProfile& beta = tc.profiles[1];
  if (beta.tuned == 1e9) {
    CHECK(beta.tuned_at_bound);
    CHECK(beta.range_at_upper_bound);
    CHECK(beta.range_upper == 1e9);
  }
  // "Not determined" means three or more in-band steps besides the tuned point.
  for (const ParameterProfile& pr : tc.profiles) {
    int in_band = -1;  // the tuned point itself
    for (const auto& pt : pr.points)
      in_band += pt.value >= pr.range_lower && pt.value <= pr.range_upper;
    CHECK(pr.undetermined == (in_band >= 3));
  }
  ro.profile_step = 0.6;
  CHECK(!run_tuning(p, ro).ok());
}

TEST_CASE("a requirement is a constraint: a violating candidate is infeasible, never the best",
          "[tune]") {
  auto p = short_problem(0.8);
  auto obj = TuningObjective::create(p, 2);
  REQUIRE(obj.ok());
  const std::vector<double> start = (*obj)->space().start();
  std::vector<TaskOutcome> outs;
  for (int t = 0; t < (*obj)->num_tasks(); ++t) outs.push_back((*obj)->evaluate_task(start, t));
  const Evaluation ok = (*obj)->combine(start, outs);
  CHECK(ok.status == EvalStatus::kOk);  // the start is the reference: "no worse" holds exactly
  CHECK(ok.violation == 0.0);
  // A peak-torque bound below what the paper's parameters apply on joint 1.
  double peak = 0;
  for (const auto& t : (*obj)->tasks()) peak = std::max(peak, t.reference.peak_applied_torque[0]);
  auto q = p;
  q.requirements.push_back(*parse_requirement(fmt::format("peak_torque[1]<={}", 0.5 * peak), "t"));
  auto obj2 = TuningObjective::create(q, 2);
  REQUIRE(obj2.ok());
  outs.clear();
  for (int t = 0; t < (*obj2)->num_tasks(); ++t) outs.push_back((*obj2)->evaluate_task(start, t));
  const Evaluation bad = (*obj2)->combine(start, outs);
  CHECK(bad.status == EvalStatus::kInfeasible);
  CHECK(bad.violation > 0.0);
  CHECK(std::isfinite(bad.cost));  // evaluated: the cost is known, but it may not be chosen
  CHECK_THAT(bad.reason, Catch::Contains("peak_torque[1]"));
  // A whole run with an unmeetable bound finds nothing feasible and names the closest point.
  TuningRunOptions ro;
  ro.pid_baseline = false;
  ro.validation.clear();
  ro.step_scenarios.clear();
  ro.optimizer.max_evals = 4;
  ro.optimizer.local = LocalAlgorithm::kNone;
  ro.optimizer.refine = RefineMethod::kNone;
  q.requirements.back().bound = 1e-3;
  auto r = run_tuning(q, ro);
  REQUIRE(r.ok());
  CHECK_FALSE(r->main.optimization.found_feasible);
  REQUIRE(r->main.optimization.closest_x.has_value());
  CHECK_THAT(infeasibility_report(*r), Catch::Contains("no candidate") &&
                                           Catch::Contains("peak_torque[1]") &&
                                           Catch::Contains("alpha="));
}

TEST_CASE("requirements parse from text and refuse bad bounds, kinds and joints", "[tune]") {
  auto r = parse_requirement("peak_torque[2] <= 20", "--require");
  REQUIRE(r.ok());
  CHECK(r->kind == RequirementKind::kPeakTorque);
  CHECK(r->joint == 2);
  CHECK(*r->bound == 20.0);
  auto s = parse_requirement("sink", "--require");
  REQUIRE(s.ok());
  CHECK_FALSE(s->bound.has_value());
  CHECK(s->floor == 0.005);
  CHECK(parse_requirement("max_error<=reference", "f").ok());
  CHECK_THAT(parse_requirement("peak_torqe<=3", "--require").message(),
             Catch::Contains("peak_torque") && Catch::Contains("--require"));
  CHECK_THAT(parse_requirement("sink<=-1", "--require").message(), Catch::Contains("[0, inf)"));
  CHECK_THAT(parse_requirement("sink<=nan", "--require").message(), Catch::Contains("[0, inf)"));
  CHECK_FALSE(parse_requirement("peak_torque[x]<=3", "f").ok());
  CHECK_FALSE(parse_requirement("sink<=", "f").ok());
  auto p = short_problem();
  p.requirements = {*parse_requirement("peak_torque[3]<=5", "f")};
  CHECK_THAT(p.Validate().message(), Catch::Contains("requirements[1].joint") && Catch::Contains("[0, 2]"));
  p.requirements = {*parse_requirement("sink", "f")};
  p.requirements[0].scenario = "paper-noise";
  CHECK_THAT(p.Validate().message(), Catch::Contains("not a tuning scenario"));
  p.requirements.clear();
  p.weights.joint_weights = {0, 0};
  CHECK_THAT(p.Validate().message(), Catch::Contains("every weight is 0"));
  p.weights.joint_weights = {1, 2, 3};
  CHECK_THAT(p.Validate().message(), Catch::Contains("the robot has 2 joints"));
}

TEST_CASE("the sum-of-IAE cost adds the joints' errors and joint weights select them", "[tune]") {
  auto p = short_problem(1.0);
  auto obj = TuningObjective::create(p, 2);
  REQUIRE(obj.ok());
  const Metrics& ref = (*obj)->tasks().front().reference;
  Metrics m = ref;
  m.iae[0] *= 2.0;  // joint 1 twice as bad, joint 2 unchanged
  const double sum_ratio = (2.0 * ref.iae[0] + ref.iae[1]) / (ref.iae[0] + ref.iae[1]);
  CHECK((*obj)->variant_cost(m, ref) == Approx(sum_ratio).epsilon(1e-14));
  p.weights.iae_form = IaeForm::kMeanJointRatio;
  auto obj_mean = TuningObjective::create(p, 2);
  REQUIRE(obj_mean.ok());
  CHECK((*obj_mean)->variant_cost(m, ref) == Approx(1.5).epsilon(1e-14));
  p.weights.iae_form = IaeForm::kSum;
  p.weights.joint_weights = {0.0, 1.0};
  auto obj_w = TuningObjective::create(p, 2);
  REQUIRE(obj_w.ok());
  CHECK((*obj_w)->variant_cost(m, ref) == Approx(1.0).epsilon(1e-14));
}

TEST_CASE("the time limit bounds the whole run: optimisation, profiles and validation", "[tune]") {
  auto p = short_problem(0.8);
  TuningRunOptions ro;
  ro.pid_baseline = true;
  ro.optimizer.max_evals = 100000;  // only the time limit can end this run
  ro.optimizer.max_time = 3.0;
  ro.optimizer.threads = 2;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = run_tuning(p, ro);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  REQUIRE(r.ok());
  CHECK(r->main.optimization.evaluations < 100000);
  CHECK_FALSE(r->partial);
  // The limit stops new work; what is running finishes (one 0.8 s candidate here), so allow a
  // generous margin for a loaded machine but far less than the budget would take.
  CHECK(wall < 3.0 + 30.0);
  bool skipped_validation = false;
  for (const auto& row : r->validation)
    for (const auto& o : row.outcomes)
      if (!o.ok && o.failure.find("time limit") != std::string::npos) skipped_validation = true;
  CHECK((skipped_validation || !r->main.skipped.empty()));
}

TEST_CASE("the main controller and the PID baseline tuned at once give the bits of one after the "
          "other", "[tune][long]") {
  auto p = short_problem(0.6);
  TuningRunOptions ro;
  ro.pid_baseline = true;
  ro.validation.clear();
  ro.step_scenarios.clear();
  ro.profile_step = 0.0;
  ro.optimizer.max_evals = 6;
  ro.optimizer.refine = RefineMethod::kNone;
  auto run = [&](int threads) {
    ro.optimizer.threads = threads;
    auto r = run_tuning(p, ro);
    INFO((r.ok() ? std::string() : r.message()));
    REQUIRE(r.ok());
    REQUIRE(r->pid.has_value());
    return *r;
  };
  const auto a = run(1), b = run(2);
  for (const auto* pair : {&a, &b}) CHECK(pair->main.optimization.evaluations == 6);
  CHECK(a.main.optimization.best_x == b.main.optimization.best_x);
  CHECK(a.pid->optimization.best_x == b.pid->optimization.best_x);
  REQUIRE(a.pid->optimization.trace.size() == b.pid->optimization.trace.size());
  for (std::size_t i = 0; i < a.pid->optimization.trace.size(); ++i)
    CHECK(a.pid->optimization.trace[i].cost == b.pid->optimization.trace[i].cost);
  CHECK(a.main.tuned_cost == b.main.tuned_cost);
  CHECK(a.pid->tuned_cost == b.pid->tuned_cost);
}

TEST_CASE("requirement descriptions carry the metric's unit, the wind-up slope's is ||K_F||_F/s") {
  // K_F's entries mix N m/(rad s) and N m/rad (eq. (9)): the slope of its norm has no SI unit
  // and is written per second of the norm, never "1/s" as if the gain were dimensionless.
  Requirement windup;
  windup.kind = RequirementKind::kWindup;
  windup.bound = 0.01;
  CHECK(windup.describe() == "windup <= 0.01 ‖K_F‖_F/s");
  Requirement sink;
  sink.bound = 0.2;
  CHECK(sink.describe() == "sink <= 0.2 rad");
  CHECK(requirement_unit(RequirementKind::kSaturatedFraction).empty());
}
