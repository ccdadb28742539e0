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

// A wind-up run: ‖K_F‖ slope over the last third (‖K_F‖_F/s), final ‖K_F‖, final integrator part.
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

TEST_CASE("Fig. 5 similarity: one verdict per controller, with evidence and test", "[studies]") {
  // The PID's θ2 IAE of 0.894 rad s (the hand-picked gains) is 165x type 1's.
  const SimulationResult p = run(1.3452, 0.8941), a = run(0.8627, 0.0054),
                         b = run(0.8996, 0.008709);
  const std::vector<ClaimVerdict> v = judge_fig5_similarity(&p, &a, &b);
  REQUIRE(v.size() == 3);
  CHECK(v[0].claim == "Fig. 5: under normal limits PID, type 1 and type 2 perform similarly");
  CHECK(v[0].controller == "PID");
  CHECK(v[1].controller == "type 1");
  CHECK(v[2].controller == "type 2");
  CHECK(v[0].measured ==
        "IAE θ1 1.35 rad s (1.56x the best, 0.863), IAE θ2 0.894 rad s (166x the best, 0.0054)");
  CHECK(v[0].verdict == Verdict::kNotReproduced);
  CHECK(v[1].verdict == Verdict::kReproduced);
  CHECK(v[2].verdict == Verdict::kReproduced);  // θ2: 0.00871 / 0.0054 = 1.61
  CHECK(v[0].number("iae_theta2") == 0.8941);
  CHECK(v[2].number("iae_theta1_min") == 0.8627);
  CHECK(v[2].number("ratio_theta2") == Approx(0.008709 / 0.0054));
  CHECK(!v[0].test.empty());
  CHECK(v[0].would_change.find("within 2x the best") != std::string::npos);
  CHECK(std::isnan(v[0].number("no such number")));
}

TEST_CASE("Fig. 5 similarity: thresholds 2x and 5x of the smallest IAE, θ1 and θ2", "[studies]") {
  const SimulationResult lo = run(1.0), mid = run(1.5);
  const auto verdict = [&](double hi1, double hi2) {
    const SimulationResult h = run(hi1, hi2);
    return judge_fig5_similarity(&h, &lo, &mid)[0].verdict;
  };
  CHECK(verdict(2.0, 0.01) == Verdict::kReproduced);
  CHECK(verdict(above(2.0), 0.01) == Verdict::kPartly);
  CHECK(verdict(5.0, 0.01) == Verdict::kPartly);
  CHECK(verdict(above(5.0), 0.01) == Verdict::kNotReproduced);
  CHECK(verdict(1.0, 0.02) == Verdict::kReproduced);  // θ2 at 2x the best 0.01
  CHECK(verdict(1.0, above(0.05)) == Verdict::kNotReproduced);
}

TEST_CASE("Fig. 5 similarity: a failed or missing run is not judged, with the reason",
          "[studies]") {
  const SimulationResult ok = run(), bad = diverged();
  const std::vector<ClaimVerdict> v = judge_fig5_similarity(&bad, &ok, nullptr);
  REQUIRE(v.size() == 3);
  for (const ClaimVerdict& c : v) {
    CHECK(c.verdict == Verdict::kNotJudged);
    CHECK(c.numbers.empty());
  }
  CHECK(v[0].measured ==
        "not judged: the PID (Fig. 5(a)) run did not complete (diverged: |theta1| = 1.2e3 rad "
        "exceeds 1e3 at t = 0.42 s); the type 2 (Fig. 5(c)) run has no result");
}

TEST_CASE("Fig. 5 similarity: a run with fewer than two joints is not judged", "[studies]") {
  SimulationResult one = run();
  one.metrics.iae = {1.0};
  const SimulationResult ok = run();
  const ClaimVerdict v = judge_fig5_similarity(&ok, &one, &ok)[1];
  CHECK(v.verdict == Verdict::kNotJudged);
  CHECK(v.measured.find("metrics for 1 joint(s), the claim needs 2") != std::string::npos);
}

TEST_CASE("Fig. 5 coupling: per controller, PID included, thresholds 0.02 and 0.1 rad",
          "[studies]") {
  const auto judge = [](double e) {
    SimulationResult p = run(), a = run(), b = run();
    p.metrics.max_abs_error[1] = e;
    return judge_fig5_coupling(&p, &a, &b);
  };
  const std::vector<ClaimVerdict> v = judge(0.1198);
  REQUIRE(v.size() == 3);
  CHECK(v[0].controller == "PID");
  CHECK(v[0].measured == "max |θ̄2 − θ2| = 0.12 rad over the run (θ1 steps by 1 rad every 1 s)");
  CHECK(v[0].verdict == Verdict::kNotReproduced);
  CHECK(v[1].verdict == Verdict::kReproduced);  // 0.005 rad
  CHECK(v[0].number("max_error_theta2") == 0.1198);
  CHECK(judge(below(0.02))[0].verdict == Verdict::kReproduced);
  CHECK(judge(0.02)[0].verdict == Verdict::kPartly);
  CHECK(judge(below(0.1))[0].verdict == Verdict::kPartly);
  CHECK(judge(0.1)[0].verdict == Verdict::kNotReproduced);
  const SimulationResult bad = diverged(), ok = run();
  const std::vector<ClaimVerdict> w = judge_fig5_coupling(&ok, &bad, &ok);
  CHECK(w[0].verdict == Verdict::kReproduced);
  CHECK(w[1].verdict == Verdict::kNotJudged);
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

TEST_CASE("Fig. 6(c): type 2 sinks more than type 1, but mostly early", "[studies]") {
  const SimulationResult a = sink_run(0.602, 0.602), b = sink_run(0.879, 0.248),
                         b1 = sink_run(0.908, 0.829);
  const std::vector<ClaimVerdict> v = judge_fig6_early_sink(&a, &b, &b1);
  REQUIRE(v.size() == 2);
  CHECK(v[0].claim == "Fig. 6(c): type 2 with γ = 0.04 almost prevents the sink");
  CHECK(v[0].measured ==
        "largest θ1 sink: type 2 γ 0.04 0.879 rad, type 1 0.602 rad: type 2 sinks more than "
        "type 1 (1.46x); type 2 γ 0.01 0.908 rad");
  CHECK(v[0].verdict == Verdict::kNotReproduced);
  // 0.248 / 0.879 = 0.28 < 0.3 of its own sink, but 0.248 / 0.602 = 0.41 of type 1's late sink
  CHECK(v[1].verdict == Verdict::kPartly);
  CHECK(v[1].number("late_sink_type2") == 0.248);
  CHECK(v[1].number("sink_type2_g001") == 0.908);
}

TEST_CASE("Fig. 6(c): thresholds 0.25x type 1's sink and 0.3x / 0.6x own sink", "[studies]") {
  const SimulationResult b1 = sink_run(0.9, 0.8);
  const auto verdicts = [&](double sa, double sb, double lb) {
    const SimulationResult a = sink_run(sa, sa), b = sink_run(sb, lb);
    const std::vector<ClaimVerdict> v = judge_fig6_early_sink(&a, &b, &b1);
    return std::make_pair(v[0].verdict, v[1].verdict);
  };
  CHECK(verdicts(4.0, 1.0, 0.1).first == Verdict::kReproduced);       // sb = 0.25 sa
  CHECK(verdicts(below(4.0), 1.0, 0.1).first == Verdict::kPartly);
  CHECK(verdicts(above(1.0), 1.0, 0.1).first == Verdict::kPartly);
  CHECK(verdicts(1.0, 1.0, 0.1).first == Verdict::kNotReproduced);    // equal: not prevented
  CHECK(verdicts(2.0, 1.0, below(0.3)).second == Verdict::kReproduced);
  CHECK(verdicts(2.0, 1.0, 0.3).second == Verdict::kPartly);
  CHECK(verdicts(2.0, 1.0, below(0.6)).second == Verdict::kPartly);
  CHECK(verdicts(2.0, 1.0, 0.6).second == Verdict::kNotReproduced);
  // Small against its own early sink but not against type 1's late sink: at most partly.
  CHECK(verdicts(0.5, 1.0, 0.2).second == Verdict::kPartly);        // 0.2 / 0.5 = 0.4
  CHECK(verdicts(0.25, 1.0, 0.2).second == Verdict::kNotReproduced);  // 0.2 / 0.25 = 0.8
}

TEST_CASE("Fig. 6(c) early sink: a run without trajectory or incomplete is not judged",
          "[studies]") {
  const SimulationResult ok = sink_run(0.5, 0.1), no_trajectory = run(), bad = diverged();
  std::vector<ClaimVerdict> v = judge_fig6_early_sink(&ok, &no_trajectory, &ok);
  CHECK(v[0].verdict == Verdict::kNotJudged);
  CHECK(v[1].verdict == Verdict::kNotJudged);
  CHECK(v[1].measured ==
        "not judged: the type 2 γ 0.04 (Fig. 6(c)) run has no recorded trajectory");
  v = judge_fig6_early_sink(&ok, &ok, &bad);
  CHECK(v[0].verdict == Verdict::kNotJudged);
  CHECK(v[0].measured.find("type 2 γ 0.01 (extra) run did not complete") != std::string::npos);
}

namespace {
// A run tracking r with a constant error `gap` on both joints over [0, 10] s (IAE against r =
// 10 gap), θ1 sink `sink`, IAE against θ̄ `iae1`.
SimulationResult tracking_run(double iae1, double gap, double sink) {
  SimulationResult r = run(iae1);
  for (int k = 0; k <= 10; ++k) {
    r.trajectory.t.push_back(k);
    r.trajectory.r.push_back(Eigen::Vector2d(0.5, 0.5));
    r.trajectory.theta.push_back(Eigen::Vector2d(0.5 - gap, 0.5 - gap));
  }
  r.metrics.max_sink_theta1 = sink;
  return r;
}
}  // namespace

TEST_CASE("iae_against_reference integrates |r − θ| on the trajectory", "[studies]") {
  CHECK(iae_against_reference(tracking_run(1.0, 0.25, 0.0), 0) == Approx(2.5));
  CHECK(std::isnan(iae_against_reference(run(), 0)));
}

TEST_CASE("Fig. 7: same reference model for the PID, improvement against r and the sink",
          "[studies]") {
  const auto judge = [](double a6_gap, double a_gap, double a6_sink, double a_sink, double a_iae,
                        double pid_iae) {
    const SimulationResult p6 = tracking_run(2.96, 0.3, 0.2), p7 = tracking_run(pid_iae, 0.3, 0.2),
                           a6 = tracking_run(4.6, a6_gap, a6_sink),
                           a = tracking_run(a_iae, a_gap, a_sink);
    return judge_fig7_slower_model(&p6, &p7, &a6, &a6, &a, &a);
  };
  const std::vector<ClaimVerdict> v = judge(0.4, 0.2, 0.602, 0.0473, 2.32, 2.5);
  REQUIRE(v.size() == 2);
  CHECK(v[0].controller == "type 1");
  CHECK(v[1].controller == "type 2 (γ 0.01)");
  CHECK(v[0].verdict == Verdict::kReproduced);
  CHECK(v[0].number("iae_r_theta1") == Approx(2.0));
  CHECK(v[0].number("iae_r_theta1_fig6") == Approx(4.0));
  CHECK(v[0].number("iae_theta1_pid_slow") == 2.5);
  CHECK(v[0].number("iae_theta1_pid_fig6") == 2.96);
  CHECK(judge(0.4, 0.2, 0.602, 0.0473, 2.5, 2.5)[0].verdict == Verdict::kPartly);  // = PID
  CHECK(judge(0.4, 0.2, 0.602, 0.0473, 2.38, 2.5)[0].verdict == Verdict::kPartly);  // > 0.95x
  CHECK(judge(0.4, 0.2, 0.602, 0.0473, 2.37, 2.5)[0].verdict == Verdict::kReproduced);
  CHECK(judge(0.4, 0.2, 0.602, 0.302, 2.0, 2.5)[0].verdict == Verdict::kPartly);  // sink > half
  CHECK(judge(0.2, 0.2, 0.602, 0.1, 2.0, 2.5)[0].verdict == Verdict::kPartly);  // IAE(r) equal
  CHECK(judge(0.2, 0.2, 0.602, 0.5, 3.0, 2.5)[0].verdict == Verdict::kNotReproduced);
  const std::vector<ClaimVerdict> n =
      judge_fig7_slower_model(nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  CHECK(n[0].verdict == Verdict::kNotJudged);
  CHECK(n[1].verdict == Verdict::kNotJudged);
}

TEST_CASE("Fig. 8 noise: per controller, thresholds 1.5 and 3 on the IAE ratio", "[studies]") {
  const auto judge = [](double a5, double a, double b5, double b) {
    const SimulationResult ra5 = run(a5), ra = run(a), rb5 = run(b5), rb = run(b);
    return judge_fig8_noise(&ra5, &ra, &rb5, &rb);
  };
  const std::vector<ClaimVerdict> v = judge(0.8627, 1.324, 0.8996, 1.713);
  REQUIRE(v.size() == 2);
  CHECK(v[0].claim == "Fig. 8: both controllers are insensitive to large velocity noise");
  CHECK(v[0].measured == "IAE θ1 noise-free → noisy: 0.863 → 1.32 rad s (1.53x)");
  CHECK(v[0].verdict == Verdict::kPartly);
  CHECK(v[1].verdict == Verdict::kPartly);
  CHECK(v[1].number("ratio") == 1.713 / 0.8996);
  CHECK(judge(1.0, below(1.5), 1.0, 1.0)[0].verdict == Verdict::kReproduced);
  CHECK(judge(1.0, 1.0, 1.0, 1.5)[1].verdict == Verdict::kPartly);
  CHECK(judge(1.0, below(3.0), 1.0, 1.0)[0].verdict == Verdict::kPartly);
  CHECK(judge(1.0, 1.0, 1.0, 3.0)[1].verdict == Verdict::kNotReproduced);
  const SimulationResult ok = run(), bad = diverged();
  const std::vector<ClaimVerdict> w = judge_fig8_noise(&ok, &ok, &bad, &ok);
  CHECK(w[0].verdict == Verdict::kReproduced);
  CHECK(w[1].verdict == Verdict::kNotJudged);
}

TEST_CASE("Fig. 9 wind-up: the committed report's numbers give reproduced", "[studies]") {
  const SimulationResult z = gain_run(1.04e5, 1.4e7, 3.54e6), e = gain_run(-3.88e4, 3.04e6, 2.26e5);
  const ClaimVerdict v = judge_fig9_windup(ControllerKind::kType1, &z, &e);
  CHECK(v.claim == "Fig. 9: with ε = ε₀ = 0 the gains K_F wind up; ε = ε₀ = 0.1 suppresses it");
  CHECK(v.controller == "type 1");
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
  CHECK(v.controller == "type 2");
  CHECK(v.measured.find("the type 2 ε = ε₀ = 0 (Fig. 9) run did not complete") != std::string::npos);
}

TEST_CASE("paper_runs: the 18 runs of Figs. 5-9 with unique ids and the seed", "[studies]") {
  const std::vector<PaperRun> runs = paper_runs(7);
  REQUIRE(runs.size() == 18);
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

TEST_CASE("judge_paper_claims: unsimulated runs give every verdict not judged", "[studies]") {
  const std::vector<ClaimVerdict> claims = judge_paper_claims(paper_runs(1));
  // Fig. 5: 3 + 3, Fig. 6: 1 + 2, Fig. 7: 2, Fig. 8: 2, Fig. 9: 2, settling: 2, MRAC: 1.
  REQUIRE(claims.size() == 18);
  for (const ClaimVerdict& c : claims) {
    CHECK(c.verdict == Verdict::kNotJudged);
    CHECK(c.measured.find("has no result") != std::string::npos);
  }
  CHECK(claims[3].claim ==
        "Fig. 5: no discernible coupling between the links (θ2 undisturbed when θ1 steps and vice "
        "versa)");
  CHECK(claims[3].controller == "PID");
  CHECK(claims[7].claim == "Fig. 6(c): type 2 with γ = 0.04 almost prevents the sink");
  CHECK(claims[14].controller == "type 2");
  CHECK(claims[16].claim ==
        "Sec. IV-E: ε = ε₀ = 0.1 ensures that the adaptive gains settle within ~20 s");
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
  CHECK(claims[3].verdict == Verdict::kNotJudged);   // coupling of the PID: no run
  CHECK(claims[4].verdict == Verdict::kReproduced);  // type 1: max |θ̄2 − θ2| = 0.005 rad
  CHECK(claims[5].verdict == Verdict::kReproduced);  // type 2
  for (size_t i = 6; i < claims.size(); ++i) CHECK(claims[i].verdict == Verdict::kNotJudged);
}

TEST_CASE("reproduce_paper refuses a thread count outside [1, kMaxThreads]", "[studies]") {
  PaperReproductionOptions o;
  o.threads = 0;
  const auto r = reproduce_paper(o);
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kInvalidInput);
}

TEST_CASE("gain settling: latest entry settle time, thresholds 25 s and 40 s", "[studies]") {
  // K_F entry 1 = 100 until t_s, then 1000; entry 2 = 1000 (settled): band 5 % of ‖K_F(T)‖.
  const auto judge = [](double t_settle) {
    SimulationResult r = run();
    r.metrics.has_gains = true;
    for (int k = 0; k <= 600; ++k) {
      const double t = k / 10.0;
      r.trajectory.t.push_back(t);
      r.trajectory.kf_dynamic.push_back(
          Eigen::Vector2d(t < t_settle ? 100.0 : 1000.0, 1000.0));
      r.trajectory.kf.push_back(Eigen::Vector2d(1.0, 2.0));
      r.trajectory.kp.push_back(Eigen::Vector2d(k % 2 == 0 ? 1.0 : -1.0, 2.0));  // noise-like
    }
    return judge_gain_settling(ControllerKind::kType1, &r);
  };
  const ClaimVerdict v = judge(20.0);
  CHECK(v.controller == "type 1");
  CHECK(v.number("settle_kf_integrator") == Approx(20.0));
  CHECK(v.number("settle_kf") == 0.0);
  CHECK(v.number("settle_kp") == 60.0);  // flips every sample: "settles" at the last one only
  CHECK(v.verdict == Verdict::kReproduced);
  CHECK(judge(25.0).verdict == Verdict::kReproduced);
  CHECK(judge(25.1).verdict == Verdict::kPartly);
  CHECK(judge(40.0).verdict == Verdict::kPartly);
  // 100 against 1000 is outside the 25 % band too, so a late step is not reproduced.
  CHECK(judge(40.1).verdict == Verdict::kNotReproduced);
  const SimulationResult none = run();
  CHECK(judge_gain_settling(ControllerKind::kType2, &none).verdict == Verdict::kNotJudged);
}

TEST_CASE("gain settling: a stationary fluctuation within 25 % is partly", "[studies]") {
  // Integrator part 1000 ± 100 (10 %) after t = 10 s, ±1000 before: outside 5 % to the end,
  // inside 25 % of ‖K(T)‖ ≈ 1100 from t = 10 s.
  SimulationResult r = run();
  r.metrics.has_gains = true;
  for (int k = 0; k <= 600; ++k) {
    const double t = k / 10.0, wiggle = (k % 2 == 0 ? 1.0 : -1.0) * (t < 10.0 ? 1000.0 : 100.0);
    r.trajectory.t.push_back(t);
    r.trajectory.kf_dynamic.push_back(Eigen::Vector2d(1000.0 + wiggle, 0.0));
    r.trajectory.kf.push_back(Eigen::Vector2d(1.0, 2.0));
    r.trajectory.kp.push_back(Eigen::Vector2d(1.0, 2.0));
  }
  const ClaimVerdict v = judge_gain_settling(ControllerKind::kType2, &r);
  CHECK(v.number("settle_kf_integrator") == 60.0);
  CHECK(v.number("settle_kf_integrator_wide") == 10.0);
  CHECK(v.verdict == Verdict::kPartly);
}

TEST_CASE("run_osp_verdict: type 1 at the paper's parameters is OSP, type 2 never", "[studies]") {
  const RunOspVerdict t1 = run_osp_verdict(ControllerSpec::paper(ControllerKind::kType1));
  REQUIRE(t1.checked);
  CHECK(t1.osp());
  // ρ* of the K_F path = min(ε0ε/(βε+α), (βε0−α)/β²) = min(0.001/1.1e8, 9e7/1e18) = 9e-11.
  CHECK(t1.kf_index == Approx(9e-11).epsilon(1e-6));
  ControllerSpec s2 = ControllerSpec::paper(ControllerKind::kType2);
  s2.filters.gamma = 0.04;
  const RunOspVerdict t2 = run_osp_verdict(s2);
  REQUIRE(t2.checked);
  CHECK_FALSE(t2.gp_osp);
  CHECK_FALSE(t2.osp());
  REQUIRE(t2.gp_negative_bands.size() == 1);
  CHECK(t2.gp_negative_bands[0].first == Approx(25.0));  // Re G_P < 0 for ω > 1/γ
  ControllerSpec z = ControllerSpec::paper(ControllerKind::kType1);
  z.filters.eps = z.filters.eps0 = 0.0;
  CHECK_FALSE(run_osp_verdict(z).osp());
  CHECK_FALSE(run_osp_verdict(ControllerSpec::paper(ControllerKind::kPid)).checked);
}
