// The generic optimisation layer on analytic objectives with known optima, so every assertion
// compares against a closed form.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "ermcsi/core/interrupt.h"
#include "ermcsi/core/progress.h"
#include "ermcsi/tune/checkpoint.h"
#include "ermcsi/tune/optimizer.h"
#include "ermcsi/tune/thread_pool.h"

using namespace ermcsi;

namespace {

/// Shifted Rosenbrock in (a, b) with a on a log scale: r = (10 (y − z²), 1 − z) with z =
/// log10(a) − 2, y = b − 1, so the optimum is a = 1000, b = 2, cost 0. Each residual is one
/// task, plus `extra_tasks` zero tasks to exercise the pool. Optional rejected region and
/// infeasible region; an optional interrupt after `interrupt_after` computed candidates.
class Rosenbrock : public Objective {
 public:
  int extra_tasks = 0;
  bool reject_high_b = false;     ///< precheck rejects b > 3
  bool infeasible_low_a = false;  ///< tasks fail for a < 10
  long interrupt_after = -1;
  mutable std::atomic<long> task_calls{0};
  mutable std::atomic<long> candidates{0};

  std::string precheck(const std::vector<double>& x) const override {
    if (reject_high_b && x[1] > 3.0) return "b > 3 violates the test constraint";
    return {};
  }
  int num_tasks() const override { return 2 + extra_tasks; }
  TaskOutcome evaluate_task(const std::vector<double>& x, int task) const override {
    ++task_calls;
    if (task == 0) {
      const long c = ++candidates;
      if (interrupt_after > 0 && c == interrupt_after) request_interrupt();
    }
    if (infeasible_low_a && x[0] < 10.0) return {false, "diverged (test)", {}, {}, 0.0, {}};
    const double z = std::log10(x[0]) - 2.0, y = x[1] - 1.0;
    TaskOutcome t;
    if (task == 0) t.residuals = {10.0 * (y - z * z)};
    if (task == 1) t.residuals = {1.0 - z};
    if (task >= 2) t.residuals = {0.0};
    t.values = t.residuals;
    return t;
  }
  Evaluation combine(const std::vector<double>&,
                     const std::vector<TaskOutcome>& tasks) const override {
    Evaluation e;
    e.cost = 0;
    for (const auto& t : tasks)
      for (double r : t.residuals) {
        e.residuals.push_back(r);
        e.cost += r * r;
      }
    return e;
  }
};

ParameterSpace rosen_space(double a0 = 10.0, double b0 = 0.0) {
  auto s = ParameterSpace::make({{"a", 1.0, 1e5, a0, ParameterScale::kLog},
                                 {"b", -1.0, 4.0, b0, ParameterScale::kLinear}});
  REQUIRE(s.ok());
  return *s;
}

std::string temp_path(const std::string& name) {
  return "/tmp/ermcsi-test-tune-" + name + "-" + std::to_string(::getpid()) + ".jsonl";
}

}  // namespace

TEST_CASE("parameter space maps log and linear parameters onto the unit box", "[tune]") {
  auto s = rosen_space();
  // Closed forms: log scale u = log(a/1)/log(1e5) → a = 1000 is u = 0.6; b = 1.5 is u = 0.5.
  const auto u = s.to_unit({1000.0, 1.5});
  CHECK(u[0] == Approx(0.6).margin(1e-15));
  CHECK(u[1] == Approx(0.5).margin(1e-15));
  const auto x = s.from_unit(u);
  CHECK(x[0] == Approx(1000.0).epsilon(1e-13));
  CHECK(x[1] == Approx(1.5).epsilon(1e-15));
  // The end points are the bounds exactly, and probes outside the box are clamped.
  CHECK(s.from_unit({0.0, 1.0}) == std::vector<double>{1.0, 4.0});
  CHECK(s.from_unit({-0.1, 1.2}) == std::vector<double>{1.0, 4.0});
  CHECK(s.index_of("b") == 1);
  CHECK(s.index_of("c") == -1);
}

TEST_CASE("parameter space refuses bad specifications with one-line messages", "[tune]") {
  using S = ParameterScale;
  auto inverted = ParameterSpace::make({{"d", 2.0, 0.5, 1.0, S::kLinear}});
  REQUIRE_FALSE(inverted.ok());
  CHECK(inverted.error().code == ErrorCode::kInvalidInput);
  CHECK_THAT(inverted.message(), Catch::Contains("d.upper") && Catch::Contains("inverted"));
  auto outside = ParameterSpace::make({{"d", 0.55, 2.0, 3.0, S::kLinear}});
  REQUIRE_FALSE(outside.ok());
  CHECK_THAT(outside.message(), Catch::Contains("d.start: value 3 is outside the allowed range [0.55, 2]"));
  auto log0 = ParameterSpace::make({{"alpha", 0.0, 1e9, 1e7, S::kLog}});
  REQUIRE_FALSE(log0.ok());
  CHECK_THAT(log0.message(), Catch::Contains("alpha.lower (log scale)"));
  CHECK_FALSE(ParameterSpace::make({}).ok());
  auto dup = ParameterSpace::make({{"d", 0.5, 2, 1, S::kLinear}, {"d", 0.5, 2, 1, S::kLinear}});
  REQUIRE_FALSE(dup.ok());
  CHECK_THAT(dup.message(), Catch::Contains("listed twice"));
  auto nan = ParameterSpace::make({{"d", std::nan(""), 2, 1, S::kLinear}});
  REQUIRE_FALSE(nan.ok());
  CHECK_THAT(nan.message(), Catch::Contains("d.lower"));
}

TEST_CASE("optimizer options are validated before any evaluation", "[tune]") {
  Rosenbrock f;
  const auto space = rosen_space();
  OptimizerOptions o;
  o.max_evals = 0;
  auto r = optimize(space, f, o);
  REQUIRE_FALSE(r.ok());
  CHECK_THAT(r.message(), Catch::Contains("max_evals: value 0 is outside the allowed range [2,"));
  o = OptimizerOptions{};
  o.global_fraction = 0.8;
  o.local_fraction = 0.5;
  CHECK_FALSE(optimize(space, f, o).ok());
  o = OptimizerOptions{};
  o.resume = true;
  CHECK_THAT(optimize(space, f, o).message(), Catch::Contains("--resume"));
  o = OptimizerOptions{};
  o.threads = 0;
  CHECK_FALSE(optimize(space, f, o).ok());
  CHECK(f.task_calls == 0);
  CHECK_FALSE(parse_global_algorithm("GN_FOO", "--algorithm").ok());
  CHECK(*parse_global_algorithm("gn_crs2_lm", "--algorithm") == GlobalAlgorithm::kCrs2Lm);
  CHECK(*parse_local_algorithm("LN_SBPLX", "--local") == LocalAlgorithm::kSbplx);
  CHECK(*parse_refine_method("ridders", "--refine") == RefineMethod::kRidders);
}

TEST_CASE("each stage alone improves a deliberately bad start of the shifted Rosenbrock",
          "[tune]") {
  // Start at a = 10, b = 0: cost 10²(−1 − 1)² + 2² = 404. The optimum is 0 at (1000, 2).
  const auto space = rosen_space(10.0, 0.0);
  SECTION("local methods") {
    for (auto alg : {LocalAlgorithm::kBobyqa, LocalAlgorithm::kSbplx, LocalAlgorithm::kCobyla}) {
      Rosenbrock f;
      OptimizerOptions o;
      o.global = GlobalAlgorithm::kNone;
      o.refine = RefineMethod::kNone;
      o.local = alg;
      o.max_evals = 2000;
      o.local_xtol = 1e-10;
      auto r = optimize(space, f, o);
      REQUIRE(r.ok());
      INFO(to_string(alg) << ": " << r->FullReport());
      CHECK(r->start_eval.cost == Approx(404.0).epsilon(1e-12));
      // All reach the curved valley floor: at least 4e4 times below the start's 404 (COBYLA's
      // linear models crawl along the valley, so it ends near 4e-3 within this budget).
      CHECK(r->best_eval.cost < 0.01);
      CHECK(r->evaluations <= o.max_evals);
      REQUIRE(r->stages.size() == 2);
      CHECK(r->stages[1].improved());
    }
  }
  SECTION("global methods, budget-limited") {
    for (auto alg : {GlobalAlgorithm::kDirectL, GlobalAlgorithm::kCrs2Lm, GlobalAlgorithm::kIsres}) {
      Rosenbrock f;
      OptimizerOptions o;
      o.global = alg;
      o.local = LocalAlgorithm::kNone;
      o.refine = RefineMethod::kNone;
      o.max_evals = 400;
      auto r = optimize(space, f, o);
      REQUIRE(r.ok());
      INFO(to_string(alg) << ": " << r->FullReport());
      // Global methods stop by budget only: exactly max_evals calls, and well below the start.
      CHECK(r->evaluations == o.max_evals);
      CHECK(r->stages[1].stop_reason == "evaluation budget");
      CHECK(r->best_eval.cost < 1.0);
    }
  }
  SECTION("Ceres refinement of the residuals") {
    Rosenbrock f;
    OptimizerOptions o;
    o.global = GlobalAlgorithm::kNone;
    o.local = LocalAlgorithm::kNone;
    o.refine = RefineMethod::kRidders;
    o.refine_max_iterations = 100;
    o.refine_step = 1e-3;
    o.max_evals = 5000;
    auto r = optimize(space, f, o);
    REQUIRE(r.ok());
    INFO(r->FullReport());
    // Gauss-Newton on a zero-residual problem converges to the exact optimum.
    CHECK(r->best_eval.cost < 1e-10);
    CHECK(r->best_x[0] == Approx(1000.0).epsilon(1e-4));
    CHECK(r->best_x[1] == Approx(2.0).epsilon(1e-4));
    CHECK(r->stages.back().ssq_before == Approx(0.5 * 404.0).epsilon(1e-12));
    CHECK(r->stages.back().ssq_after < 1e-10);
  }
}

TEST_CASE("the full pipeline reports which stage improved what, within the budget", "[tune]") {
  Rosenbrock f;
  const auto space = rosen_space(10.0, 0.0);
  OptimizerOptions o;
  o.max_evals = 300;
  auto r = optimize(space, f, o);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  REQUIRE(r->stages.size() == 4);
  CHECK(r->stages[0].name == "start");
  CHECK(r->stages[1].algorithm == "GN_DIRECT_L");
  CHECK(r->stages[2].algorithm == "LN_BOBYQA");
  long sum = 0;
  for (const auto& s : r->stages) {
    CHECK(s.evaluations <= s.budget);
    CHECK(s.cost_after <= s.cost_before);
    sum += s.evaluations;
  }
  CHECK(sum == r->evaluations);
  CHECK(r->evaluations <= 300);
  CHECK(r->stages[1].improved());
  CHECK(r->best_eval.cost < 1e-6);
  // Trace: one entry per call, best is monotone and ends at the best cost.
  REQUIRE(static_cast<long>(r->trace.size()) == r->evaluations);
  for (std::size_t i = 1; i < r->trace.size(); ++i) CHECK(r->trace[i].best <= r->trace[i - 1].best);
  CHECK(r->trace.back().best == r->best_eval.cost);
  CHECK(r->computed + r->cache_hits + r->rejected == r->evaluations);
}

TEST_CASE("constraint violations are rejected before evaluation and counted", "[tune]") {
  Rosenbrock f;
  f.reject_high_b = true;
  f.infeasible_low_a = true;
  const auto space = rosen_space(100.0, 0.0);
  OptimizerOptions o;
  o.max_evals = 200;
  o.refine = RefineMethod::kNone;
  auto r = optimize(space, f, o);
  REQUIRE(r.ok());
  INFO(r->FullReport());
  long rejected = 0, infeasible = 0;
  for (const auto& t : r->trace) {
    rejected += t.status == EvalStatus::kRejected;
    infeasible += t.status == EvalStatus::kInfeasible;
  }
  // DIRECT samples b = 4 − 5/6 > 3 and a < 10 in its first trisections, so both regions are hit.
  CHECK(r->rejected > 0);
  CHECK(r->infeasible > 0);
  CHECK(r->rejected == rejected);
  CHECK(r->infeasible == infeasible);
  // A rejected candidate never reaches the tasks: every task call belongs to a computed point.
  CHECK(f.task_calls == r->computed * f.num_tasks());
  CHECK(r->found_feasible);
  CHECK(r->best_x[1] <= 3.0);
  CHECK(r->best_x[0] >= 10.0);
  CHECK(r->best_eval.cost < 1e-3);
}

TEST_CASE("same seed gives the same result on 1 and 4 threads", "[tune]") {
  const auto space = rosen_space(10.0, 0.0);
  auto run = [&](int threads, unsigned long seed) {
    Rosenbrock f;
    f.extra_tasks = 5;
    OptimizerOptions o;
    o.global = GlobalAlgorithm::kCrs2Lm;  // randomised, so the seed matters
    o.max_evals = 150;
    o.threads = threads;
    o.seed = seed;
    auto r = optimize(space, f, o);
    REQUIRE(r.ok());
    return *r;
  };
  const auto a = run(1, 7), b = run(4, 7), c = run(1, 8);
  REQUIRE(a.trace.size() == b.trace.size());
  for (std::size_t i = 0; i < a.trace.size(); ++i) CHECK(a.trace[i].cost == b.trace[i].cost);
  CHECK(a.best_x == b.best_x);
  CHECK(a.best_eval.cost == b.best_eval.cost);
  // A different seed takes a different path (CRS2's initial population is random).
  bool differs = a.trace.size() != c.trace.size();
  for (std::size_t i = 0; !differs && i < a.trace.size(); ++i)
    differs = a.trace[i].cost != c.trace[i].cost;
  CHECK(differs);
}

TEST_CASE("thread pool runs every index exactly once", "[tune]") {
  ThreadPool pool(3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(17);
    pool.run(17, [&](int i) { ++hits[static_cast<std::size_t>(i)]; });
    for (auto& h : hits) CHECK(h == 1);
  }
}

TEST_CASE("an interrupted run resumes from its checkpoint to the uninterrupted answer", "[tune]") {
  const auto space = rosen_space(10.0, 0.0);
  OptimizerOptions o;
  o.max_evals = 120;
  o.global = GlobalAlgorithm::kCrs2Lm;
  const std::string full_path = temp_path("full"), part_path = temp_path("part");
  o.checkpoint_path = full_path;
  Rosenbrock f_full;
  auto full = optimize(space, f_full, o);
  REQUIRE(full.ok());
  REQUIRE_FALSE(full->partial);

  clear_interrupt();
  Rosenbrock f_part;
  f_part.interrupt_after = 40;
  o.checkpoint_path = part_path;
  auto part = optimize(space, f_part, o);
  clear_interrupt();
  REQUIRE(part.ok());
  CHECK(part->partial);
  CHECK(part->computed == 40);
  CHECK(part->evaluations < full->evaluations);

  Rosenbrock f_resume;
  o.resume = true;
  auto resumed = optimize(space, f_resume, o);
  REQUIRE(resumed.ok());
  CHECK_FALSE(resumed->partial);
  CHECK(resumed->replayed == 40);
  CHECK(resumed->computed == full->computed - 40);
  CHECK(resumed->evaluations == full->evaluations);
  CHECK(resumed->best_x == full->best_x);
  CHECK(resumed->best_eval.cost == full->best_eval.cost);
  REQUIRE(resumed->trace.size() == full->trace.size());
  for (std::size_t i = 0; i < full->trace.size(); ++i)
    CHECK(resumed->trace[i].cost == full->trace[i].cost);

  // The resumed checkpoint now holds every distinct evaluation: resuming again computes nothing.
  Rosenbrock f_again;
  auto again = optimize(space, f_again, o);
  REQUIRE(again.ok());
  CHECK(again->computed == 0);
  CHECK(again->best_eval.cost == full->best_eval.cost);

  // A checkpoint from different settings is refused, not silently mixed in.
  o.seed = 99;
  auto other = optimize(space, f_again, o);
  REQUIRE_FALSE(other.ok());
  CHECK_THAT(other.message(), Catch::Contains("different problem"));
  std::remove(full_path.c_str());
  std::remove(part_path.c_str());
}

TEST_CASE("a truncated last checkpoint line is ignored, a corrupt middle line is an error",
          "[tune]") {
  const std::string path = temp_path("trunc");
  CheckpointRecord r{"global", {0.5, 0.25}, {1.0, 2.0}, {EvalStatus::kOk, 1.5, {1.0, -2.0}, ""}};
  CheckpointRecord bad{"local", {0.1, 0.2}, {3.0, 4.0}, {EvalStatus::kInfeasible, INFINITY, {}, "x"}};
  {
    std::ofstream out(path);
    out << checkpoint_header_line("fp") << "\n" << checkpoint_record_line(r) << "\n"
        << checkpoint_record_line(bad) << "\n" << checkpoint_record_line(r).substr(0, 20);
  }
  std::vector<std::string> warnings;
  auto recs = read_checkpoint(path, "fp", &warnings);
  REQUIRE(recs.ok());
  REQUIRE(recs->size() == 2);
  CHECK((*recs)[0].unit == r.unit);
  CHECK((*recs)[0].eval.cost == 1.5);
  CHECK((*recs)[0].eval.residuals == r.eval.residuals);
  CHECK((*recs)[1].eval.status == EvalStatus::kInfeasible);
  CHECK(std::isinf((*recs)[1].eval.cost));
  CHECK(warnings.size() == 1);
  {
    std::ofstream out(path);
    out << checkpoint_header_line("fp") << "\n{broken\n" << checkpoint_record_line(r) << "\n";
  }
  auto broken = read_checkpoint(path, "fp", nullptr);
  REQUIRE_FALSE(broken.ok());
  CHECK_THAT(broken.message(), Catch::Contains("line 2"));
  std::remove(path.c_str());
}

TEST_CASE("progress line text and durations", "[tune]") {
  CHECK(format_duration(42.4) == "42s");
  CHECK(format_duration(192) == "3m12s");
  CHECK(format_duration(3720) == "1h02m");
  CHECK(format_duration(-1) == "--");
  CHECK(ProgressLine::compose("tune global", 120, 400, "best 0.97", 72.0) ==
        "tune global  120/400 evals  best 0.97  ETA 1m12s");
  clear_interrupt();
  CHECK_FALSE(interrupt_requested());
  request_interrupt();
  CHECK(interrupt_requested());
  clear_interrupt();
}
