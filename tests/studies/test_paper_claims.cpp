// The claim judges of studies/paper_claims.h on hand-made SimulationResults: every verdict,
// every threshold from both sides, failed runs, and the wiring of studies/paper_reproduction.h.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>

#include "ermcsi/studies/paper_claims.h"
#include "ermcsi/studies/paper_reproduction.h"

using namespace ermcsi;

namespace {

// A completed two-joint run with the given IAE of θ1 and θ2 (rad s).
SimulationResult run(double iae1 = 1.0, double iae2 = 0.01) {
  SimulationResult r;
  r.metrics.iae = {iae1, iae2};
  r.metrics.max_abs_error = {0.3, 0.005};
  return r;
}

SimulationResult diverged() {
  SimulationResult r = run();
  r.termination = Termination::kDiverged;
  r.termination_detail = "|theta1| = 1.2e3 rad exceeds 1e3 at t = 0.42 s";
  return r;
}

// A run whose sink is `early` (rad) at t = 1 s and `late` (rad) at t = 5 s, both with r1 = 0;
// θ1 = −10 rad at t = 6 s does not count (r1 = 1).
SimulationResult sink_run(double early, double late) {
  SimulationResult r = run();
  const auto sample = [&](double t, double r1, double theta1) {
    r.trajectory.t.push_back(t);
    r.trajectory.r.push_back(Eigen::Vector2d(r1, 0.0));
    r.trajectory.theta.push_back(Eigen::Vector2d(theta1, 0.0));
  };
  sample(1.0, 0.0, -early);
  sample(5.0, 0.0, -late);
  sample(6.0, 1.0, -10.0);
  r.metrics.max_sink_theta1 = std::max(early, late);
  return r;
}

// A wind-up run: ‖K_F‖ slope over the last third (1/s), final ‖K_F‖, final integrator part.
SimulationResult gain_run(double slope, double kf, double integrator) {
  SimulationResult r = run();
  r.metrics.has_gains = true;
  r.metrics.kf_norm_slope_last_third = slope;
  r.metrics.kf_norm_final = kf;
  r.metrics.kf_integrator_norm_final = integrator;
  return r;
}

double above(double x) { return std::nextafter(x, HUGE_VAL); }
double below(double x) { return std::nextafter(x, -HUGE_VAL); }

}  // namespace

TEST_CASE("to_string of Verdict gives the words of the committed report", "[studies]") {
  CHECK(to_string(Verdict::kReproduced) == "reproduced");
  CHECK(to_string(Verdict::kPartly) == "partly");
  CHECK(to_string(Verdict::kNotReproduced) == "not reproduced");
  CHECK(to_string(Verdict::kNotJudged) == "not judged");
}

TEST_CASE("Fig. 5 similarity: measured text and numbers as in the committed report", "[studies]") {
  const SimulationResult p = run(1.3452, 0.8941), a = run(0.8627, 0.0054),
                         b = run(0.8996, 0.008709);
  const ClaimVerdict v = judge_fig5_similarity(&p, &a, &b);
  CHECK(v.claim == "Fig. 5: under normal limits PID, type 1 and type 2 perform similarly");
  CHECK(v.measured ==
        "IAE θ1 (rad s): PID 1.35, type 1 0.863, type 2 0.9; θ2: 0.894, 0.0054, 0.00871");
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("iae_theta1_pid") == 1.3452);
  CHECK(v.number("iae_theta2_type2") == 0.008709);
  CHECK(v.number("iae_theta1_min") == 0.8627);
  CHECK(v.number("iae_theta1_max") == 1.3452);
  CHECK(std::isnan(v.number("no such number")));
}

TEST_CASE("Fig. 5 similarity: thresholds 2x and 5x of the smallest IAE", "[studies]") {
  const SimulationResult lo = run(1.0), mid = run(1.5);
  const auto verdict = [&](double hi) {
    const SimulationResult h = run(hi);
    return judge_fig5_similarity(&h, &lo, &mid).verdict;
  };
  CHECK(verdict(2.0) == Verdict::kReproduced);
  CHECK(verdict(above(2.0)) == Verdict::kPartly);
  CHECK(verdict(5.0) == Verdict::kPartly);
  CHECK(verdict(above(5.0)) == Verdict::kNotReproduced);
}

TEST_CASE("Fig. 5 similarity: a failed or missing run is not judged, with the reason",
          "[studies]") {
  const SimulationResult ok = run(), bad = diverged();
  const ClaimVerdict v = judge_fig5_similarity(&bad, &ok, nullptr);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.claim == "Fig. 5: under normal limits PID, type 1 and type 2 perform similarly");
  CHECK(v.measured ==
        "not judged: the PID (Fig. 5(a)) run did not complete (diverged: |theta1| = 1.2e3 rad "
        "exceeds 1e3 at t = 0.42 s); the type 2 (Fig. 5(c)) run has no result");
  CHECK(v.numbers.empty());
}

TEST_CASE("Fig. 5 similarity: a run with fewer than two joints is not judged", "[studies]") {
  SimulationResult one = run();
  one.metrics.iae = {1.0};
  const SimulationResult ok = run();
  const ClaimVerdict v = judge_fig5_similarity(&ok, &one, &ok);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.measured.find("metrics for 1 joint(s), the claim needs 2") != std::string::npos);
}

TEST_CASE("Fig. 5 coupling: thresholds 0.02 and 0.1 rad on the larger θ2 error", "[studies]") {
  const auto judge = [](double e1, double e2) {
    SimulationResult a = run(), b = run();
    a.metrics.max_abs_error[1] = e1;
    b.metrics.max_abs_error[1] = e2;
    return judge_fig5_coupling(&a, &b);
  };
  const ClaimVerdict v = judge(0.005959, 0.01681);
  CHECK(v.measured ==
        "max |θ̄2 − θ2|: type 1 0.00596 rad, type 2 0.0168 rad (θ1 steps of 1 rad at t = 0, 1, "
        "2, …)");
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("max_error_theta2") == 0.01681);
  CHECK(judge(below(0.02), 0.0).verdict == Verdict::kReproduced);
  CHECK(judge(0.0, 0.02).verdict == Verdict::kPartly);
  CHECK(judge(below(0.1), 0.01).verdict == Verdict::kPartly);
  CHECK(judge(0.01, 0.1).verdict == Verdict::kNotReproduced);
  const SimulationResult bad = diverged();
  CHECK(judge_fig5_coupling(&bad, &bad).verdict == Verdict::kNotJudged);
}

TEST_CASE("Fig. 6(b) sink: reproduced above 1e-3 rad", "[studies]") {
  const auto judge = [](double sink) {
    SimulationResult a = run();
    a.metrics.max_sink_theta1 = sink;
    return judge_fig6_sink(&a);
  };
  const ClaimVerdict v = judge(0.602);
  CHECK(v.claim == "Fig. 6(b): with strict limits θ1 sinks below 0 with type 1");
  CHECK(v.measured == "largest θ1 sink while r1 = 0: 0.602 rad");
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("sink_theta1") == 0.602);
  CHECK(judge(above(1e-3)).verdict == Verdict::kReproduced);
  CHECK(judge(1e-3).verdict == Verdict::kNotReproduced);
  CHECK(judge(0.0).verdict == Verdict::kNotReproduced);
  CHECK(judge_fig6_sink(nullptr).verdict == Verdict::kNotJudged);
}

TEST_CASE("late_sink_theta1 counts t >= t0 with r1 <= 0 only", "[studies]") {
  const SimulationResult r = sink_run(0.9, 0.25);
  CHECK(late_sink_theta1(r, 0.0) == 0.9);
  CHECK(late_sink_theta1(r, 1.0) == 0.9);
  CHECK(late_sink_theta1(r, above(1.0)) == 0.25);
  CHECK(late_sink_theta1(r, 5.5) == 0.0);
  CHECK(late_sink_theta1(sink_run(-0.1, -0.2), 0.0) == 0.0);  // θ1 never below 0
  CHECK(late_sink_theta1(run(), 0.0) == 0.0);                 // no trajectory
}

TEST_CASE("Fig. 6(c) early sink: the committed report's numbers give partly", "[studies]") {
  const SimulationResult a = sink_run(0.602, 0.602), b = sink_run(0.879, 0.248),
                         b1 = sink_run(0.908, 0.829);
  const ClaimVerdict v = judge_fig6_early_sink(&a, &b, &b1);
  CHECK(v.measured ==
        "θ1 sink over the whole run / after t = 4 s: type 1 0.602 / 0.602 rad, type 2 γ 0.04 "
        "0.879 / 0.248 rad, type 2 γ 0.01 0.908 / 0.829 rad");
  CHECK(v.verdict == Verdict::kPartly);  // early only, but a deeper sink than type 1
  CHECK(v.number("late_sink_type2") == 0.248);
  CHECK(v.number("sink_type2_g001") == 0.908);
}

TEST_CASE("Fig. 6(c) early sink: thresholds 0.3x own sink and 0.5x type 1 late sink", "[studies]") {
  const SimulationResult b1 = sink_run(0.9, 0.8);
  const auto verdict = [&](double sa, double la, double sb, double lb) {
    const SimulationResult a = sink_run(sa, la), b = sink_run(sb, lb);
    return judge_fig6_early_sink(&a, &b, &b1).verdict;
  };
  // Early only (lb < 0.3 sb) and better (lb < 0.5 la, sb < sa).
  CHECK(verdict(2.0, 0.4, 1.0, below(0.2)) == Verdict::kReproduced);
  CHECK(verdict(2.0, 0.4, 1.0, 0.2) == Verdict::kPartly);          // lb = 0.5 la: not better
  CHECK(verdict(1.0, 0.4, 1.0, below(0.2)) == Verdict::kPartly);   // sb = sa: not better
  CHECK(verdict(0.6, 0.6, 1.0, below(0.3)) == Verdict::kPartly);   // early only
  CHECK(verdict(0.6, 0.6, 1.0, 0.3) == Verdict::kPartly);          // not early, lb < la
  CHECK(verdict(0.3, 0.3, 1.0, 0.3) == Verdict::kNotReproduced);   // neither, lb = la
  CHECK(verdict(0.3, 0.25, 1.0, 0.3) == Verdict::kNotReproduced);  // neither, lb > la
}

TEST_CASE("Fig. 6(c) early sink: a run without trajectory or incomplete is not judged",
          "[studies]") {
  const SimulationResult ok = sink_run(0.5, 0.1), no_trajectory = run(), bad = diverged();
  ClaimVerdict v = judge_fig6_early_sink(&ok, &no_trajectory, &ok);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.measured == "not judged: the type 2 γ 0.04 (Fig. 6(c)) run has no recorded trajectory");
  v = judge_fig6_early_sink(&ok, &ok, &bad);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.measured.find("type 2 γ 0.01 (extra) run did not complete") != std::string::npos);
}

TEST_CASE("Fig. 7 slower model: better than PID and improved over Fig. 6(b)", "[studies]") {
  const auto judge = [](double p, double a6, double a, double b) {
    SimulationResult rp = run(p), ra6 = run(a6), ra = run(a), rb = run(b);
    ra6.metrics.max_sink_theta1 = 0.602;
    ra.metrics.max_sink_theta1 = 0.0473;
    return judge_fig7_slower_model(&rp, &ra6, &ra, &rb);
  };
  const ClaimVerdict v = judge(5.016, 4.617, 2.322, 2.504);
  CHECK(v.claim ==
        "Fig. 7: with t_s = 0.35 s type 1 and 2 improve much and beat the PID of Fig. 6(a)");
  CHECK(v.measured ==
        "IAE θ1: PID (strict) 5.02, type 1 t_s 0.3 → 0.35: 4.62 → 2.32, type 2 (t_s 0.35) 2.5; "
        "sink type 1 0.602 → 0.0473 rad");
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("sink_theta1_type1") == 0.0473);
  CHECK(judge(5.0, 4.0, 4.0, 2.0).verdict == Verdict::kPartly);  // better, not improved (equal)
  CHECK(judge(3.0, 4.0, 2.0, 3.0).verdict == Verdict::kPartly);  // improved, type 2 = PID
  CHECK(judge(2.0, 4.0, 2.0, 1.0).verdict == Verdict::kPartly);  // improved, type 1 = PID
  CHECK(judge(2.0, 1.0, 3.0, 1.0).verdict == Verdict::kNotReproduced);
  CHECK(judge_fig7_slower_model(nullptr, nullptr, nullptr, nullptr).verdict == Verdict::kNotJudged);
}

TEST_CASE("Fig. 8 noise: thresholds 1.5 and 3 on the larger IAE ratio", "[studies]") {
  const auto judge = [](double a5, double a, double b5, double b) {
    const SimulationResult ra5 = run(a5), ra = run(a), rb5 = run(b5), rb = run(b);
    return judge_fig8_noise(&ra5, &ra, &rb5, &rb);
  };
  const ClaimVerdict v = judge(0.8627, 1.324, 0.8996, 1.713);
  CHECK(v.claim == "Fig. 8: both controllers are insensitive to large velocity noise");
  CHECK(v.measured == "IAE θ1 noise-free → noisy: type 1 0.863 → 1.32, type 2 0.9 → 1.71");
  CHECK(v.verdict == Verdict::kPartly);
  CHECK(v.number("ratio") == 1.713 / 0.8996);
  CHECK(judge(1.0, below(1.5), 1.0, 1.0).verdict == Verdict::kReproduced);
  CHECK(judge(1.0, 1.0, 1.0, 1.5).verdict == Verdict::kPartly);
  CHECK(judge(1.0, below(3.0), 1.0, 1.0).verdict == Verdict::kPartly);
  CHECK(judge(1.0, 1.0, 1.0, 3.0).verdict == Verdict::kNotReproduced);
  const SimulationResult ok = run(), bad = diverged();
  CHECK(judge_fig8_noise(&ok, &ok, &bad, &ok).verdict == Verdict::kNotJudged);
}

TEST_CASE("Fig. 9 wind-up: the committed report's numbers give reproduced", "[studies]") {
  const SimulationResult z = gain_run(1.04e5, 1.4e7, 3.54e6), e = gain_run(-3.88e4, 3.04e6, 2.26e5);
  const ClaimVerdict v = judge_fig9_windup(ControllerKind::kType1, &z, &e);
  CHECK(v.claim ==
        "Fig. 9 (type1): with ε = ε0 = 0 the gains K_F wind up; ε = ε0 = 0.1 suppresses it");
  CHECK(v.measured ==
        "‖K_F‖ slope over the last 20 s: 1.04e+05 /s (ε 0) vs -3.88e+04 /s (ε 0.1); final ‖K_F‖ "
        "1.4e+07 vs 3.04e+06; integrator part 3.54e+06 vs 2.26e+05");
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(v.number("slope_eps01") == -3.88e4);
  CHECK(v.number("kf_integrator_eps0") == 3.54e6);
}

TEST_CASE("Fig. 9 wind-up: thresholds slope > 0, 2x integrator, 0.3x slope", "[studies]") {
  const auto verdict = [](double sz, double iz, double se, double ie) {
    const SimulationResult z = gain_run(sz, 1.0, iz), e = gain_run(se, 1.0, ie);
    return judge_fig9_windup(ControllerKind::kType2, &z, &e).verdict;
  };
  const double sz = 10.0, limit = 0.3 * sz;
  CHECK(verdict(sz, above(2.0), below(limit), 1.0) == Verdict::kReproduced);
  CHECK(verdict(sz, 2.0, below(limit), 1.0) == Verdict::kPartly);  // integrator = 2x: no wind-up
  CHECK(verdict(sz, above(2.0), limit, 1.0) == Verdict::kPartly);  // slope = 0.3x: not suppressed
  CHECK(verdict(0.0, 10.0, -1.0, 1.0) == Verdict::kPartly);        // no slope: no wind-up
  CHECK(verdict(0.0, 10.0, 0.0, 1.0) == Verdict::kNotReproduced);  // neither
  CHECK(verdict(sz, 2.0, limit, 1.0) == Verdict::kNotReproduced);
  const SimulationResult ok = gain_run(1.0, 1.0, 1.0), bad = diverged();
  const ClaimVerdict v = judge_fig9_windup(ControllerKind::kType2, &bad, &ok);
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.claim.rfind("Fig. 9 (type2): ", 0) == 0);
  CHECK(v.measured.find("the type2 ε = ε0 = 0 (Fig. 9) run did not complete") != std::string::npos);
}

TEST_CASE("paper_runs: the 17 runs of Figs. 5-9 with unique ids and the seed", "[studies]") {
  const std::vector<PaperRun> runs = paper_runs(7);
  REQUIRE(runs.size() == 17);
  std::set<std::string> ids;
  for (const PaperRun& r : runs) {
    ids.insert(r.id);
    CHECK(r.scenario.noise.seed == 7);
    CHECK_FALSE(r.simulated);
  }
  CHECK(ids.size() == runs.size());
  CHECK(runs.front().id == "fig5-pid");
  CHECK(runs.back().id == "fig9-type2-eps01");
  CHECK(runs.back().figure == "Fig. 9(d)");
  CHECK(runs.back().controller.filters.eps0 == 0.1);
}

TEST_CASE("judge_paper_claims: unsimulated runs give nine not-judged claims", "[studies]") {
  const std::vector<ClaimVerdict> claims = judge_paper_claims(paper_runs(1));
  REQUIRE(claims.size() == 9);
  for (const ClaimVerdict& c : claims) {
    CHECK(c.verdict == Verdict::kNotJudged);
    CHECK(c.measured.find("has no result") != std::string::npos);
  }
  CHECK(claims[1].claim ==
        "Fig. 5: no discernible coupling between the links (θ2 undisturbed when θ1 steps and vice "
        "versa)");
  CHECK(claims[3].claim ==
        "Fig. 6(c): type 2 with γ = 0.04 almost prevents the sink; it appears only in the early "
        "stages of adaptation");
  CHECK(claims[7].claim ==
        "Fig. 9 (type2): with ε = ε0 = 0 the gains K_F wind up; ε = ε0 = 0.1 suppresses it");
}

TEST_CASE("judge_paper_claims: each claim reads the runs of its figure", "[studies]") {
  std::vector<PaperRun> runs = paper_runs(1);
  for (PaperRun& r : runs)
    if (r.id == "fig5-type1" || r.id == "fig5-type2") {
      r.result = run(1.0, 0.001);
      r.simulated = true;
    }
  const std::vector<ClaimVerdict> claims = judge_paper_claims(runs);
  CHECK(claims[0].verdict == Verdict::kNotJudged);   // needs fig5-pid too
  CHECK(claims[1].verdict == Verdict::kReproduced);  // max |θ̄2 − θ2| = 0.005 rad
  for (size_t i = 2; i < claims.size(); ++i) CHECK(claims[i].verdict == Verdict::kNotJudged);
}

TEST_CASE("reproduce_paper refuses a thread count outside [1, kMaxThreads]", "[studies]") {
  PaperReproductionOptions o;
  o.threads = 0;
  const auto r = reproduce_paper(o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kInvalidInput);
}
