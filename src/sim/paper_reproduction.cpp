#include "ermcsi/sim/paper_reproduction.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {

Status PaperReproductionOptions::Validate() const {
  return limits::require_int_within_limit("threads", threads, 1, limits::kMaxThreads,
                                          "kMaxThreads");
}

const PaperRun* PaperReproduction::find(const std::string& id) const {
  for (const PaperRun& r : runs)
    if (r.id == id) return &r;
  return nullptr;
}

namespace {

PaperRun make_run(const std::string& id, const std::string& figure, const std::string& scenario,
                  ControllerKind kind, std::string description) {
  PaperRun r;
  r.id = id;
  r.figure = figure;
  r.scenario = *builtin_scenario(scenario);
  r.controller = ControllerSpec::paper(kind);
  r.description = std::move(description);
  return r;
}

std::string num(double v, int digits = 3) { return fmt::format("{:.{}g}", v, digits); }

// Largest −θ1 while r1 <= 0 after t0, from the recorded 1 ms trajectory.
double late_sink(const SimulationResult& r, double t0) {
  double s = 0.0;
  const Trajectory& tr = r.trajectory;
  for (size_t k = 0; k < tr.t.size(); ++k)
    if (tr.t[k] >= t0 && tr.r[k](0) <= 0.0) s = std::max(s, -tr.theta[k](0));
  return s;
}

}  // namespace

Expected<PaperReproduction> reproduce_paper(const PaperReproductionOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  const auto start = std::chrono::steady_clock::now();
  PaperReproduction out;
  out.options.check_convergence = options.check_convergence;
  out.options.check_sensitivity = options.check_convergence;
  std::vector<PaperRun>& runs = out.runs;
  runs.push_back(make_run("fig5-pid", "Fig. 5(a)", "paper-normal", ControllerKind::kPid,
                          "PID (our gains), normal limits 30/11 N m"));
  runs.push_back(make_run("fig5-type1", "Fig. 5(b)", "paper-normal", ControllerKind::kType1,
                          "type 1, α 1e7, β 1e9, ε 0.1, normal limits"));
  runs.push_back(make_run("fig5-type2", "Fig. 5(c)", "paper-normal", ControllerKind::kType2,
                          "type 2, γ 0.01, τ √2, normal limits"));
  runs.push_back(make_run("fig6-pid", "Fig. 6(a)", "paper-strict", ControllerKind::kPid,
                          "PID (same gains, anti-windup on), strict limits 20/7.3 N m"));
  runs.back().controller.anti_windup = true;
  runs.push_back(make_run("fig6-type1", "Fig. 6(b)", "paper-strict", ControllerKind::kType1,
                          "type 1, strict limits"));
  runs.push_back(make_run("fig6-type2", "Fig. 6(c)", "paper-strict", ControllerKind::kType2,
                          "type 2 with γ = 0.04, strict limits"));
  runs.back().controller.filters.gamma = 0.04;
  runs.push_back(make_run("fig6-type2-g001", "(extra)", "paper-strict", ControllerKind::kType2,
                          "type 2 with γ = 0.01, strict limits (to isolate the effect of γ)"));
  runs.push_back(make_run("fig7-type1", "Fig. 7(a)", "paper-strict-slow", ControllerKind::kType1,
                          "type 1, strict limits, t_s = 0.35 s"));
  runs.push_back(make_run("fig7-type2", "Fig. 7(b)", "paper-strict-slow", ControllerKind::kType2,
                          "type 2 (γ 0.01), strict limits, t_s = 0.35 s"));
  runs.push_back(make_run("fig8-type1", "Fig. 8(a)", "paper-noise", ControllerKind::kType1,
                          "type 1, velocity noise σ 2/3 rad/s, hold 10 ms, clip ±2"));
  runs.push_back(make_run("fig8-type2", "Fig. 8(b)", "paper-noise", ControllerKind::kType2,
                          "type 2, velocity noise"));
  for (const char* type : {"type1", "type2"})
    for (double e : {0.0, 0.1}) {
      const ControllerKind kind = std::string(type) == "type1" ? ControllerKind::kType1
                                                                : ControllerKind::kType2;
      const std::string fig = std::string(type) == "type1" ? (e == 0.0 ? "Fig. 9(a)" : "Fig. 9(b)")
                                                           : (e == 0.0 ? "Fig. 9(c)" : "Fig. 9(d)");
      runs.push_back(make_run(fmt::format("fig9-{}-eps{}", type, e == 0.0 ? "0" : "01"), fig,
                              "paper-windup", kind,
                              fmt::format("{}, ε = ε0 = {}, noise, 60 s", type, e)));
      runs.back().controller.filters.eps = e;
      runs.back().controller.filters.eps0 = e;
    }
  for (PaperRun& r : runs) r.scenario.noise.seed = options.seed;

  // Longest runs first so that two threads finish together.
  std::vector<size_t> order(runs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    const auto cost = [&](size_t i) {
      return runs[i].scenario.duration * (runs[i].scenario.noise.enabled() ? 5.0 : 1.0);
    };
    return cost(a) > cost(b);
  });
  std::atomic<size_t> next{0};
  const auto worker = [&]() {
    for (size_t k; (k = next.fetch_add(1)) < order.size();) {
      PaperRun& r = runs[order[k]];
      auto res = simulate(r.scenario, r.controller, out.options);
      if (res.ok())
        r.result = std::move(*res);
      else
        r.error = res.message();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < options.threads; ++i) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();

  // The paper's qualitative claims, each judged from the runs.
  const auto get = [&](const std::string& id) -> const SimulationResult* {
    const PaperRun* r = out.find(id);
    return r && r->error.empty() ? &r->result : nullptr;
  };
  const auto iae = [](const SimulationResult* r, int j) { return r->metrics.iae[static_cast<size_t>(j)]; };
  {
    const auto *p = get("fig5-pid"), *a = get("fig5-type1"), *b = get("fig5-type2");
    PaperClaim c{"Fig. 5: under normal limits PID, type 1 and type 2 perform similarly", "", ""};
    if (p && a && b) {
      c.measured = fmt::format("IAE θ1 (rad s): PID {}, type 1 {}, type 2 {}; θ2: {}, {}, {}",
                               num(iae(p, 0)), num(iae(a, 0)), num(iae(b, 0)), num(iae(p, 1)),
                               num(iae(a, 1)), num(iae(b, 1)));
      const double lo = std::min({iae(p, 0), iae(a, 0), iae(b, 0)});
      const double hi = std::max({iae(p, 0), iae(a, 0), iae(b, 0)});
      c.verdict = hi <= 2.0 * lo ? "reproduced" : hi <= 5.0 * lo ? "partly" : "not reproduced";
    } else {
      c.measured = "a run failed";
      c.verdict = "not reproduced";
    }
    out.claims.push_back(c);
  }
  {
    const auto *a = get("fig5-type1"), *b = get("fig5-type2");
    PaperClaim c{"Fig. 5: no discernible coupling between the links (θ2 undisturbed when θ1 "
                 "steps and vice versa)", "", ""};
    if (a && b) {
      c.measured = fmt::format(
          "max |θ̄2 − θ2|: type 1 {} rad, type 2 {} rad (θ1 steps of 1 rad at t = 0, 1, 2, …)",
          num(a->metrics.max_abs_error[1]), num(b->metrics.max_abs_error[1]));
      const double w = std::max(a->metrics.max_abs_error[1], b->metrics.max_abs_error[1]);
      c.verdict = w < 0.02 ? "reproduced" : w < 0.1 ? "partly" : "not reproduced";
    }
    out.claims.push_back(c);
  }
  {
    const auto *a = get("fig6-type1");
    PaperClaim c{"Fig. 6(b): with strict limits θ1 sinks below 0 with type 1", "", ""};
    if (a) {
      c.measured = fmt::format("largest θ1 sink while r1 = 0: {} rad", num(a->metrics.max_sink_theta1));
      c.verdict = a->metrics.max_sink_theta1 > 1e-3 ? "reproduced" : "not reproduced";
    }
    out.claims.push_back(c);
  }
  {
    const auto *a = get("fig6-type1"), *b = get("fig6-type2"), *b1 = get("fig6-type2-g001");
    PaperClaim c{"Fig. 6(c): type 2 with γ = 0.04 almost prevents the sink; it appears only in "
                 "the early stages of adaptation", "", ""};
    if (a && b && b1) {
      const double la = late_sink(*a, 4.0), lb = late_sink(*b, 4.0), lb1 = late_sink(*b1, 4.0);
      c.measured = fmt::format(
          "θ1 sink over the whole run / after t = 4 s: type 1 {} / {} rad, type 2 γ 0.04 {} / {} "
          "rad, type 2 γ 0.01 {} / {} rad",
          num(a->metrics.max_sink_theta1), num(la), num(b->metrics.max_sink_theta1), num(lb),
          num(b1->metrics.max_sink_theta1), num(lb1));
      const bool early_only = lb < 0.3 * b->metrics.max_sink_theta1;
      const bool better_than_type1 = lb < 0.5 * la && b->metrics.max_sink_theta1 < a->metrics.max_sink_theta1;
      c.verdict = early_only && better_than_type1 ? "reproduced"
                  : (early_only || lb < la)      ? "partly"
                                                 : "not reproduced";
    }
    out.claims.push_back(c);
  }
  {
    const auto *p = get("fig6-pid"), *a = get("fig7-type1"), *b = get("fig7-type2"),
               *a6 = get("fig6-type1");
    PaperClaim c{"Fig. 7: with t_s = 0.35 s type 1 and 2 improve much and beat the PID of Fig. 6(a)",
                 "", ""};
    if (p && a && b && a6) {
      c.measured = fmt::format(
          "IAE θ1: PID (strict) {}, type 1 t_s 0.3 → 0.35: {} → {}, type 2 (t_s 0.35) {}; sink "
          "type 1 {} → {} rad",
          num(iae(p, 0)), num(iae(a6, 0)), num(iae(a, 0)), num(iae(b, 0)),
          num(a6->metrics.max_sink_theta1), num(a->metrics.max_sink_theta1));
      const bool better = iae(a, 0) < iae(p, 0) && iae(b, 0) < iae(p, 0);
      const bool improved = iae(a, 0) < iae(a6, 0);
      c.verdict = better && improved ? "reproduced" : (better || improved) ? "partly"
                                                                           : "not reproduced";
    }
    out.claims.push_back(c);
  }
  {
    const auto *a = get("fig8-type1"), *b = get("fig8-type2"), *a5 = get("fig5-type1"),
               *b5 = get("fig5-type2");
    PaperClaim c{"Fig. 8: both controllers are insensitive to large velocity noise", "", ""};
    if (a && b && a5 && b5) {
      c.measured = fmt::format("IAE θ1 noise-free → noisy: type 1 {} → {}, type 2 {} → {}",
                               num(iae(a5, 0)), num(iae(a, 0)), num(iae(b5, 0)), num(iae(b, 0)));
      const double ra = iae(a, 0) / iae(a5, 0), rb = iae(b, 0) / iae(b5, 0);
      c.verdict = std::max(ra, rb) < 1.5 ? "reproduced" : std::max(ra, rb) < 3 ? "partly"
                                                                               : "not reproduced";
    }
    out.claims.push_back(c);
  }
  for (const char* type : {"type1", "type2"}) {
    const auto *z = get(fmt::format("fig9-{}-eps0", type)), *e = get(fmt::format("fig9-{}-eps01", type));
    PaperClaim c{fmt::format("Fig. 9 ({}): with ε = ε0 = 0 the gains K_F wind up; ε = ε0 = 0.1 "
                             "suppresses it",
                             type),
                 "", ""};
    if (z && e) {
      c.measured = fmt::format(
          "‖K_F‖ slope over the last 20 s: {} /s (ε 0) vs {} /s (ε 0.1); final ‖K_F‖ {} vs {}; "
          "integrator part {} vs {}",
          num(z->metrics.kf_norm_slope_last_third), num(e->metrics.kf_norm_slope_last_third),
          num(z->metrics.kf_norm_final), num(e->metrics.kf_norm_final),
          num(z->metrics.kf_integrator_norm_final), num(e->metrics.kf_integrator_norm_final));
      const double sz = z->metrics.kf_norm_slope_last_third, se = e->metrics.kf_norm_slope_last_third;
      const bool windup = sz > 0.0 && z->metrics.kf_integrator_norm_final > 2.0 * e->metrics.kf_integrator_norm_final;
      // Suppressed: the gain no longer grows (slope at most 30 % of the wind-up slope, or falling).
      const bool suppressed = se < 0.3 * sz;
      c.verdict = windup && suppressed ? "reproduced" : (windup || suppressed) ? "partly"
                                                                                : "not reproduced";
    } else {
      c.measured = "a run failed";
      c.verdict = "not reproduced";
    }
    out.claims.push_back(c);
  }
  out.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ermcsi
