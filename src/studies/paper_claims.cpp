#include "ermcsi/studies/paper_claims.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <utility>

#include "ermcsi/sim/metrics.h"

namespace ermcsi {

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kReproduced:
      return "reproduced";
    case Verdict::kPartly:
      return "partly";
    case Verdict::kNotReproduced:
      return "not reproduced";
    case Verdict::kNotJudged:
      return "not judged";
  }
  return "?";
}

double ClaimVerdict::number(const std::string& name) const {
  for (const ClaimNumber& n : numbers)
    if (n.name == name) return n.value;
  return std::numeric_limits<double>::quiet_NaN();
}

double iae_against_reference(const SimulationResult& r, int joint) {
  const Trajectory& tr = r.trajectory;
  const size_t n = std::min(tr.t.size(), std::min(tr.r.size(), tr.theta.size()));
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (size_t k = 1; k < n; ++k)
    sum += 0.5 * (tr.t[k] - tr.t[k - 1]) *
           (std::abs(tr.r[k](joint) - tr.theta[k](joint)) +
            std::abs(tr.r[k - 1](joint) - tr.theta[k - 1](joint)));
  return sum;
}

double gain_settle_time(const SimulationResult& r, int which, double band_fraction) {
  const Trajectory& tr = r.trajectory;
  const std::vector<Eigen::VectorXd>& g = which == 0 ? tr.kp : which == 1 ? tr.kf : tr.kf_dynamic;
  const size_t n = std::min(tr.t.size(), g.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  const double band = band_fraction * g[n - 1].norm();  // flattened entries: ‖·‖_F
  double latest = tr.t[0];
  std::vector<double> t(tr.t.begin(), tr.t.begin() + static_cast<long>(n)), y(n);
  for (Eigen::Index e = 0; e < g[0].size(); ++e) {
    for (size_t k = 0; k < n; ++k) y[k] = g[k](e);
    latest = std::max(latest, settle_time(t, y, band));
  }
  return latest;
}

double late_sink_theta1(const SimulationResult& r, double t0) {
  double s = 0.0;
  const Trajectory& tr = r.trajectory;
  const size_t n = std::min(tr.t.size(), std::min(tr.r.size(), tr.theta.size()));
  for (size_t k = 0; k < n; ++k)
    if (tr.t[k] >= t0 && tr.r[k](0) <= 0.0) s = std::max(s, -tr.theta[k](0));
  return s;
}

namespace {

constexpr size_t kJoints = 2;  // every claim is about the paper's two-link arm (section IV-A)

std::string num(double v, int digits = 3) { return fmt::format("{:.{}g}", v, digits); }

// One run a claim needs, with the name the reason of kNotJudged gives it.
struct Needed {
  Needed(std::string role, const SimulationResult* run, bool needs_trajectory = false)
      : role(std::move(role)), run(run), needs_trajectory(needs_trajectory) {}
  std::string role;
  const SimulationResult* run;
  bool needs_trajectory;
};

// Why `n` cannot be judged from, or empty when it can.
std::string unusable(const Needed& n) {
  const SimulationResult* r = n.run;
  if (r == nullptr) return fmt::format("the {} run has no result", n.role);
  if (!r->completed())
    return fmt::format("the {} run did not complete ({}: {})", n.role, to_string(r->termination),
                       r->termination_detail);
  const Metrics& m = r->metrics;
  if (m.iae.size() < kJoints || m.max_abs_error.size() < kJoints)
    return fmt::format("the {} run has metrics for {} joint(s), the claim needs {}", n.role,
                       m.iae.size(), kJoints);
  if (n.needs_trajectory && r->trajectory.t.empty())
    return fmt::format("the {} run has no recorded trajectory", n.role);
  return "";
}

// True, with c->verdict kNotJudged and every reason in c->measured, when a run is unusable.
bool not_judged(std::initializer_list<Needed> runs, ClaimVerdict* c) {
  std::string why;
  for (const Needed& n : runs)
    if (const std::string u = unusable(n); !u.empty()) why += (why.empty() ? "" : "; ") + u;
  if (why.empty()) return false;
  c->verdict = Verdict::kNotJudged;
  c->measured = "not judged: " + why;
  return true;
}

ClaimVerdict make_claim(std::string text) {
  ClaimVerdict c;
  c.claim = std::move(text);
  return c;
}

// Reproduced when both conditions hold, partly when one does.
Verdict both_or_one(bool a, bool b) {
  return a && b ? Verdict::kReproduced : (a || b) ? Verdict::kPartly : Verdict::kNotReproduced;
}

double iae(const SimulationResult* r, int j) { return r->metrics.iae[static_cast<size_t>(j)]; }

// Three-level verdict of a "smaller is better" measurement x against two thresholds.
Verdict below_thresholds(double x, double reproduced_below, double partly_below) {
  return x < reproduced_below ? Verdict::kReproduced
         : x < partly_below   ? Verdict::kPartly
                              : Verdict::kNotReproduced;
}

}  // namespace


namespace {

const char* const kFig5Names[] = {"PID", "type 1", "type 2"};

}  // namespace

std::vector<ClaimVerdict> judge_fig5_similarity(const SimulationResult* p,
                                                const SimulationResult* a,
                                                const SimulationResult* b) {
  const SimulationResult* runs[] = {p, a, b};
  std::vector<ClaimVerdict> out;
  ClaimVerdict all =
      make_claim("Fig. 5: under normal limits PID, type 1 and type 2 perform similarly");
  if (not_judged({{"PID (Fig. 5(a))", p}, {"type 1 (Fig. 5(b))", a}, {"type 2 (Fig. 5(c))", b}},
                 &all)) {
    for (const char* name : kFig5Names) {
      out.push_back(all);
      out.back().controller = name;
    }
    return out;
  }
  const double lo1 = std::min({iae(p, 0), iae(a, 0), iae(b, 0)});
  const double lo2 = std::min({iae(p, 1), iae(a, 1), iae(b, 1)});
  for (int k = 0; k < 3; ++k) {
    ClaimVerdict c = all;
    c.controller = kFig5Names[k];
    const SimulationResult* r = runs[k];
    const double q1 = iae(r, 0) / lo1, q2 = iae(r, 1) / lo2, q = std::max(q1, q2);
    c.measured = fmt::format(
        "IAE θ1 {} rad s ({}x the best, {}), IAE θ2 {} rad s ({}x the best, {})", num(iae(r, 0)),
        num(q1), num(lo1), num(iae(r, 1)), num(q2), num(lo2));
    c.test = "IAE of θ1 and of θ2 each at most 2x the smallest of the three controllers: "
             "reproduced; at most 5x: partly; else not reproduced";
    c.verdict = q <= 2.0 ? Verdict::kReproduced : q <= 5.0 ? Verdict::kPartly
                                                           : Verdict::kNotReproduced;
    c.would_change = c.verdict == Verdict::kReproduced
                         ? fmt::format("an IAE above 2x the best (θ1 > {} or θ2 > {} rad s)",
                                       num(2 * lo1), num(2 * lo2))
                         : fmt::format("both IAEs within 2x the best (θ1 <= {}, θ2 <= {} rad s)",
                                       num(2 * lo1), num(2 * lo2));
    c.numbers = {{"iae_theta1", iae(r, 0), "rad s"}, {"iae_theta2", iae(r, 1), "rad s"},
                 {"ratio_theta1", q1, ""},           {"ratio_theta2", q2, ""},
                 {"iae_theta1_min", lo1, "rad s"},   {"iae_theta2_min", lo2, "rad s"}};
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ClaimVerdict> judge_fig5_coupling(const SimulationResult* p, const SimulationResult* a,
                                              const SimulationResult* b) {
  const SimulationResult* runs[] = {p, a, b};
  const char* roles[] = {"PID (Fig. 5(a))", "type 1 (Fig. 5(b))", "type 2 (Fig. 5(c))"};
  std::vector<ClaimVerdict> out;
  for (int k = 0; k < 3; ++k) {
    ClaimVerdict c = make_claim(
        "Fig. 5: no discernible coupling between the links (θ2 undisturbed when θ1 steps and "
        "vice versa)");
    c.controller = kFig5Names[k];
    if (not_judged({{roles[k], runs[k]}}, &c)) {
      out.push_back(std::move(c));
      continue;
    }
    const double e = runs[k]->metrics.max_abs_error[1];
    c.measured = fmt::format("max |θ̄2 − θ2| = {} rad over the run (θ1 steps by 1 rad every 1 s)",
                             num(e));
    c.test = "max |θ̄2 − θ2| (an upper bound on the coupling: it includes joint 2's own "
             "tracking error) below 0.02 rad: reproduced; below 0.1 rad: partly";
    c.verdict = below_thresholds(e, 0.02, 0.1);
    c.would_change = c.verdict == Verdict::kReproduced
                         ? "a θ2 error of 0.02 rad or more"
                         : "a θ2 error below 0.02 rad (or, to clear a larger bound, a measure "
                           "of θ2's error restricted to the θ1 steps)";
    c.numbers = {{"max_error_theta2", e, "rad"}};
    out.push_back(std::move(c));
  }
  return out;
}

ClaimVerdict judge_fig6_sink(const SimulationResult* a) {
  ClaimVerdict c = make_claim("Fig. 6(b): with strict limits θ1 sinks below 0 with type 1");
  c.controller = "type 1";
  if (not_judged({{"type 1 (Fig. 6(b))", a}}, &c)) return c;
  const double sink = a->metrics.max_sink_theta1;
  c.measured = fmt::format("largest θ1 sink while r1 = 0: {} rad", num(sink));
  c.test = "largest −θ1 while r1 = 0 above 1e-3 rad: reproduced; else not reproduced";
  c.verdict = sink > 1e-3 ? Verdict::kReproduced : Verdict::kNotReproduced;
  c.would_change = c.verdict == Verdict::kReproduced ? "a sink of at most 1e-3 rad"
                                                     : "a sink above 1e-3 rad";
  c.numbers = {{"sink_theta1", sink, "rad"}};
  return c;
}

std::vector<ClaimVerdict> judge_fig6_early_sink(const SimulationResult* a,
                                                const SimulationResult* b,
                                                const SimulationResult* b1) {
  ClaimVerdict prevents =
      make_claim("Fig. 6(c): type 2 with γ = 0.04 almost prevents the sink");
  ClaimVerdict early = make_claim(
      "Fig. 6(c): with type 2 (γ = 0.04) the sink appears only in the early stages of "
      "adaptation");
  prevents.controller = early.controller = "type 2 (γ 0.04)";
  if (not_judged({{"type 1 (Fig. 6(b))", a, true},
                  {"type 2 γ 0.04 (Fig. 6(c))", b, true},
                  {"type 2 γ 0.01 (extra)", b1, true}},
                 &prevents)) {
    early.verdict = prevents.verdict;
    early.measured = prevents.measured;
    return {prevents, early};
  }
  constexpr double kLate = 4.0;  // s: "after the early stages of adaptation"
  const double sa = a->metrics.max_sink_theta1, sb = b->metrics.max_sink_theta1,
               sb1 = b1->metrics.max_sink_theta1;
  const double la = late_sink_theta1(*a, kLate), lb = late_sink_theta1(*b, kLate),
               lb1 = late_sink_theta1(*b1, kLate);
  const std::vector<ClaimNumber> numbers = {
      {"sink_type1", sa, "rad"},       {"late_sink_type1", la, "rad"},
      {"sink_type2", sb, "rad"},       {"late_sink_type2", lb, "rad"},
      {"sink_type2_g001", sb1, "rad"}, {"late_sink_type2_g001", lb1, "rad"}};
  prevents.measured = fmt::format(
      "largest θ1 sink: type 2 γ 0.04 {} rad, type 1 {} rad: type 2 sinks {} than type 1 "
      "({}x); type 2 γ 0.01 {} rad",
      num(sb), num(sa), sb > sa ? "more" : "less", num(sb / sa), num(sb1));
  prevents.test = "type 2's sink at most 0.25x type 1's: reproduced; below type 1's: partly; "
                  "else not reproduced";
  prevents.verdict = sb <= 0.25 * sa ? Verdict::kReproduced
                     : sb < sa       ? Verdict::kPartly
                                     : Verdict::kNotReproduced;
  prevents.would_change =
      prevents.verdict == Verdict::kNotReproduced
          ? fmt::format("a type-2 sink below type 1's {} rad", num(sa))
          : fmt::format("a type-2 sink above 0.25x type 1's ({} rad)", num(0.25 * sa));
  prevents.numbers = numbers;
  early.measured = fmt::format(
      "θ1 sink after t = 4 s / whole run: type 2 γ 0.04 {} / {} rad ({}x), type 1 {} / {} rad, "
      "type 2 γ 0.01 {} / {} rad",
      num(lb), num(sb), num(lb / sb), num(la), num(sa), num(lb1), num(sb1));
  // "Only early" needs the late sink small both against the run's own early sink and against
  // type 1's late sink (type 1 sinks throughout): a large early sink alone must not pass it.
  const auto ratio = [](double late, double ref) {
    return ref > 0 ? late / ref : (late > 0 ? INFINITY : 0.0);
  };
  const double q = std::max(ratio(lb, sb), ratio(lb, la));
  early.test = "sink after t = 4 s below 0.3x both the run's whole-run sink and type 1's sink "
               "after 4 s: reproduced; below 0.6x both: partly; else not reproduced";
  early.verdict = below_thresholds(q, 0.3, 0.6);
  early.would_change =
      early.verdict == Verdict::kReproduced
          ? fmt::format("a late sink of {} rad or more", num(0.3 * std::min(sb, la)))
          : fmt::format("a late sink below {} rad (0.3x of {} rad)", num(0.3 * std::min(sb, la)),
                        num(std::min(sb, la)));
  early.numbers = numbers;
  return {prevents, early};
}

std::vector<ClaimVerdict> judge_fig7_slower_model(const SimulationResult* p6,
                                                  const SimulationResult* p7,
                                                  const SimulationResult* a6,
                                                  const SimulationResult* b6,
                                                  const SimulationResult* a,
                                                  const SimulationResult* b) {
  std::vector<ClaimVerdict> out;
  const SimulationResult* fig6[] = {a6, b6};
  const SimulationResult* fig7[] = {a, b};
  const char* names[] = {"type 1", "type 2 (γ 0.01)"};
  for (int k = 0; k < 2; ++k) {
    ClaimVerdict c = make_claim(
        "Fig. 7: with t_s = 0.35 s type 1 and 2 improve much and beat the PID of Fig. 6(a)");
    c.controller = names[k];
    if (not_judged({{"PID (Fig. 6(a))", p6, true},
                    {"PID on t_s = 0.35 s (extra)", p7, true},
                    {std::string(names[k]) + " (Fig. 6)", fig6[k], true},
                    {std::string(names[k]) + " (Fig. 7)", fig7[k], true}},
                   &c)) {
      out.push_back(std::move(c));
      continue;
    }
    const SimulationResult *r6 = fig6[k], *r = fig7[k];
    const double s6 = r6->metrics.max_sink_theta1, s7 = r->metrics.max_sink_theta1;
    const double e6 = iae_against_reference(*r6, 0), e7 = iae_against_reference(*r, 0);
    const double ep6 = iae_against_reference(*p6, 0), ep7 = iae_against_reference(*p7, 0);
    c.measured = fmt::format(
        "same reference model (t_s 0.35 s), IAE θ1 against θ̄: {} {} vs PID {} rad s; against r "
        "(independent of t_s), t_s 0.3 → 0.35 s: {} → {} rad s (PID {} → {}); θ1 sink {} → {} "
        "rad. For comparison, the PID of Fig. 6(a) on t_s 0.3 s: IAE θ1 against θ̄ {} rad s",
        names[k], num(iae(r, 0)), num(iae(p7, 0)), num(e6), num(e7), num(ep6), num(ep7), num(s6),
        num(s7), num(iae(p6, 0)));
    const bool improved = s7 <= 0.5 * s6 && e7 < e6;
    // "Beat" needs a margin: a few per cent is within what a re-tuning of either moves.
    const bool better = iae(r, 0) <= 0.95 * iae(p7, 0);
    c.test = "improved: the θ1 sink at least halves and the IAE of θ1 against r falls from "
             "t_s 0.3 to 0.35 s; beats the PID: IAE of θ1 against the t_s 0.35 s model at most "
             "0.95x the PID's on that model. Both: reproduced; one: partly";
    c.verdict = both_or_one(improved, better);
    c.would_change =
        better ? fmt::format("an IAE θ1 above 0.95x the PID's ({} rad s)", num(0.95 * iae(p7, 0)))
               : fmt::format("an IAE θ1 at most 0.95x the PID's ({} rad s)",
                             num(0.95 * iae(p7, 0)));
    c.would_change += improved ? "; a sink above half of Fig. 6's" : "; a sink at most half of "
                                                                     "Fig. 6's and a lower IAE "
                                                                     "against r";
    c.numbers = {{"iae_theta1", iae(r, 0), "rad s"},     {"iae_theta1_pid_slow", iae(p7, 0), "rad s"},
                 {"iae_theta1_pid_fig6", iae(p6, 0), "rad s"}, {"iae_r_theta1", e7, "rad s"},
                 {"iae_r_theta1_fig6", e6, "rad s"},     {"sink", s7, "rad"},
                 {"sink_fig6", s6, "rad"}};
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<ClaimVerdict> judge_fig8_noise(const SimulationResult* a5, const SimulationResult* a,
                                           const SimulationResult* b5, const SimulationResult* b) {
  std::vector<ClaimVerdict> out;
  const SimulationResult* clean[] = {a5, b5};
  const SimulationResult* noisy[] = {a, b};
  const char* names[] = {"type 1", "type 2"};
  const char* figs[][2] = {{"Fig. 5(b)", "Fig. 8(a)"}, {"Fig. 5(c)", "Fig. 8(b)"}};
  for (int k = 0; k < 2; ++k) {
    ClaimVerdict c = make_claim("Fig. 8: both controllers are insensitive to large velocity noise");
    c.controller = names[k];
    if (not_judged({{fmt::format("{} noise-free ({})", names[k], figs[k][0]), clean[k]},
                    {fmt::format("{} noisy ({})", names[k], figs[k][1]), noisy[k]}},
                   &c)) {
      out.push_back(std::move(c));
      continue;
    }
    const double q = iae(noisy[k], 0) / iae(clean[k], 0);
    c.measured = fmt::format("IAE θ1 noise-free → noisy: {} → {} rad s ({}x)",
                             num(iae(clean[k], 0)), num(iae(noisy[k], 0)), num(q));
    c.test = "noisy / noise-free IAE of θ1 below 1.5: reproduced; below 3: partly";
    c.verdict = below_thresholds(q, 1.5, 3.0);
    c.would_change = c.verdict == Verdict::kReproduced ? "a ratio of 1.5 or more"
                                                       : "a ratio below 1.5";
    c.numbers = {{"iae_theta1_clean", iae(clean[k], 0), "rad s"},
                 {"iae_theta1_noisy", iae(noisy[k], 0), "rad s"},
                 {"ratio", q, ""}};
    out.push_back(std::move(c));
  }
  return out;
}

ClaimVerdict judge_fig9_windup(ControllerKind kind, const SimulationResult* z,
                               const SimulationResult* e) {
  const std::string type = to_string(kind);
  ClaimVerdict c = make_claim(
      "Fig. 9: with ε = ε₀ = 0 the gains K_F wind up; ε = ε₀ = 0.1 suppresses it");
  c.controller = kind == ControllerKind::kType1 ? "type 1" : kind == ControllerKind::kType2
                                                                 ? "type 2"
                                                                 : type;
  if (not_judged({{c.controller + " ε = ε₀ = 0 (Fig. 9)", z},
                  {c.controller + " ε = ε₀ = 0.1 (Fig. 9)", e}},
                 &c))
    return c;
  const Metrics &mz = z->metrics, &me = e->metrics;
  c.measured = fmt::format(
      "‖K_F‖ slope over the last 20 s: {} /s (ε 0) vs {} /s (ε 0.1); final ‖K_F‖ {} vs {}; "
      "integrator part {} vs {}",
      num(mz.kf_norm_slope_last_third), num(me.kf_norm_slope_last_third), num(mz.kf_norm_final),
      num(me.kf_norm_final), num(mz.kf_integrator_norm_final), num(me.kf_integrator_norm_final));
  const double sz = mz.kf_norm_slope_last_third, se = me.kf_norm_slope_last_third;
  const bool windup = sz > 0.0 && mz.kf_integrator_norm_final > 2.0 * me.kf_integrator_norm_final;
  // Suppressed: the gain no longer grows (slope at most 30 % of the wind-up slope, or falling).
  const bool suppressed = se < 0.3 * sz;
  c.test = "wind-up: ε 0 slope of ‖K_F‖ over the last third > 0 and its final integrator part "
           "> 2x the ε 0.1 run's; suppressed: ε 0.1 slope < 0.3x the ε 0 slope. Both: "
           "reproduced; one: partly";
  c.verdict = both_or_one(windup, suppressed);
  c.would_change = fmt::format(
      "{}; {}", windup ? "a non-positive ε 0 slope or an integrator ratio of 2 or less"
                       : "a positive ε 0 slope with an integrator ratio above 2",
      suppressed ? fmt::format("an ε 0.1 slope of {} /s or more", num(0.3 * sz))
                 : fmt::format("an ε 0.1 slope below {} /s", num(0.3 * sz)));
  c.numbers = {{"slope_eps0", sz, "‖K_F‖_F/s"},
               {"slope_eps01", se, "‖K_F‖_F/s"},
               {"kf_final_eps0", mz.kf_norm_final, ""},
               {"kf_final_eps01", me.kf_norm_final, ""},
               {"kf_integrator_eps0", mz.kf_integrator_norm_final, ""},
               {"kf_integrator_eps01", me.kf_integrator_norm_final, ""}};
  return c;
}

ClaimVerdict judge_gain_settling(ControllerKind kind, const SimulationResult* e) {
  ClaimVerdict c = make_claim(
      "Sec. IV-E: ε = ε₀ = 0.1 ensures that the adaptive gains settle within ~20 s");
  c.controller = kind == ControllerKind::kType1 ? "type 1" : "type 2";
  if (not_judged({{c.controller + " ε = ε₀ = 0.1 (Fig. 9)", e, true}}, &c)) return c;
  if (e->trajectory.kf_dynamic.empty() || e->trajectory.kp.empty()) {
    c.measured = "not judged: the run recorded no adaptive gains";
    return c;
  }
  const double ki = gain_settle_time(*e, 2), kf = gain_settle_time(*e, 1),
               kp = gain_settle_time(*e, 0), wide = gain_settle_time(*e, 2, kGainSettleWideBand);
  const double T = e->trajectory.t.back();
  c.measured = fmt::format(
      "every entry within {} % of ‖·(T)‖_F of its final value from t = {} s for the integrator "
      "part of K_F (within {} % from t = {} s); from {} s for the whole K_F and {} s for K_P, "
      "whose proportional part β y_E sᵀ follows the measurement noise at every instant (run "
      "length {} s)",
      num(100 * kGainSettleBand), num(ki), num(100 * kGainSettleWideBand), num(wide), num(kf),
      num(kp), num(T));
  c.test = "latest settle time over the entries of K_F's integrator part (the adapted, wind-up "
           "prone part) in the 5 % band at most 25 s: reproduced; in the 25 % band by 25 s or the "
           "5 % band by 40 s: partly; else not reproduced (a gain still moving at the end "
           "settles only at T)";
  c.verdict = ki <= 25.0                      ? Verdict::kReproduced
              : (wide <= 25.0 || ki <= 40.0) ? Verdict::kPartly
                                             : Verdict::kNotReproduced;
  c.would_change = c.verdict == Verdict::kReproduced
                       ? "an entry leaving its 5 % band after 25 s"
                       : c.verdict == Verdict::kPartly
                             ? "every entry inside its 5 % band by 25 s (reproduced), or outside "
                               "the 25 % band after 25 s (not reproduced)"
                             : "every entry inside its 25 % band by 25 s";
  c.numbers = {{"settle_kf_integrator", ki, "s"}, {"settle_kf_integrator_wide", wide, "s"},
               {"settle_kf", kf, "s"},            {"settle_kp", kp, "s"},
               {"duration", T, "s"}};
  return c;
}

}  // namespace ermcsi
