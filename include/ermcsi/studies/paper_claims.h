// The qualitative claims of the paper's simulation study (section IV-E, Figs. 5–9), one function
// per claim. Each takes only the runs it needs and returns a typed verdict with the evidence text
// and the numbers it decided on. A null run, a run that did not complete (Termination other than
// kCompleted) or one without the data the claim reads gives Verdict::kNotJudged with the reason.
// The runs themselves are in studies/paper_reproduction.h; rendering in report/simulation_report.h.
#pragma once

#include <string>
#include <vector>

#include "ermcsi/sim/controllers.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {

enum class Verdict {
  kReproduced,     ///< the measurement shows what the paper says
  kPartly,         ///< part of the statement holds, or it holds only roughly
  kNotReproduced,  ///< the measurement contradicts the statement
  kNotJudged,      ///< a needed run failed or lacks the data (ClaimVerdict::measured says why)
};
/// "reproduced", "partly", "not reproduced", "not judged" (the words of
/// reports/paper/simulation.md).
std::string to_string(Verdict verdict);

/// One number a verdict was decided on (or that the evidence text quotes).
struct ClaimNumber {
  std::string name;  ///< stable key, e.g. "iae_theta1_pid"; each judge_* documents its keys
  double value = 0.0;
  std::string unit;  ///< "rad", "rad s", "1/s", "" for ratios and gains
};

struct ClaimVerdict {
  std::string claim;  ///< the paper's statement
  /// The controller the verdict is about ("PID", "type 1", "type 2 (γ 0.04)", …); empty when
  /// the claim compares runs of one controller only or is about the whole figure.
  std::string controller;
  Verdict verdict = Verdict::kNotJudged;
  std::string measured;  ///< the evidence (numbers from the runs), or why it was not judged
  std::string test;      ///< the rule that decided the verdict, with its thresholds
  std::string would_change;  ///< what measurement would move the verdict to another one
  std::vector<ClaimNumber> numbers;  ///< empty when kNotJudged
  /// The value of the number called `name`; NaN when there is none.
  double number(const std::string& name) const;
};

/// Fig. 5: under normal limits PID, type 1 and type 2 perform similarly; one verdict per
/// controller (PID, type 1, type 2 in that order). With q_j = the controller's IAE of θj over the
/// smallest of the three: reproduced when q_1 and q_2 are at most 2, partly at most 5.
/// Numbers: iae_theta1, iae_theta2 (rad s), ratio_theta1, ratio_theta2, iae_theta1_min,
/// iae_theta2_min (rad s).
std::vector<ClaimVerdict> judge_fig5_similarity(const SimulationResult* pid,
                                                const SimulationResult* type1,
                                                const SimulationResult* type2);

/// Fig. 5: no discernible coupling between the links (θ2 undisturbed by the θ1 steps); one
/// verdict per controller (PID, type 1, type 2). The test bounds the coupling from above by
/// max_t |θ̄2 − θ2| (it includes joint 2's own tracking error): reproduced below 0.02 rad,
/// partly below 0.1 rad. Numbers: max_error_theta2 (rad).
std::vector<ClaimVerdict> judge_fig5_coupling(const SimulationResult* pid,
                                              const SimulationResult* type1,
                                              const SimulationResult* type2);

/// Fig. 6(b): with strict limits θ1 sinks below 0 with type 1. Reproduced when the largest
/// −θ1 while r1 = 0 exceeds 1e-3 rad, else not reproduced. Numbers: sink_theta1 (rad).
ClaimVerdict judge_fig6_sink(const SimulationResult* type1);

/// The largest −θ1 while r1 <= 0 at t >= t0 (s) on the recorded trajectory, rad (0 if none).
double late_sink_theta1(const SimulationResult& result, double t0);

/// ∫_0^T |r_j − θ_j| dt on the recorded trajectory (trapezoid rule), rad s: the tracking error
/// against the square-wave reference itself, which does not depend on the reference model (so
/// runs with different t_s compare like with like). NaN without a trajectory.
double iae_against_reference(const SimulationResult& result, int joint);

/// Fig. 6(c), two verdicts on type 2 with γ = 0.04, with s = whole-run sink and l = sink after
/// t = 4 s (late_sink_theta1). [0] "almost prevents the sink": reproduced when s(type 2) <=
/// 0.25 s(type 1), partly when s(type 2) < s(type 1), else not reproduced. [1] "it appears only
/// in the early stages": reproduced when l(type 2) < 0.3 s(type 2), partly below 0.6 s(type 2).
/// Needs the recorded trajectories. Numbers: sink_{type1,type2,type2_g001} and
/// late_sink_{type1,type2,type2_g001} (rad).
std::vector<ClaimVerdict> judge_fig6_early_sink(const SimulationResult* type1,
                                                const SimulationResult* type2_gamma004,
                                                const SimulationResult* type2_gamma001);

/// Fig. 7: with t_s = 0.35 s type 1 and 2 improve much and beat the PID of Fig. 6(a); one
/// verdict per controller (type 1, type 2). Improved: the θ1 sink at least halves from Fig. 6
/// and the IAE of θ1 against r (iae_against_reference) falls. Beats the PID: its IAE of θ1
/// against the same t_s = 0.35 s model is at most 0.95x the PID's on that model (`pid_slow`,
/// tuned for the strict limits). Reproduced when both, partly when one. The PID of Fig. 6(a) on t_s = 0.3 s
/// (`pid_strict`) is quoted beside. Numbers: iae_theta1, iae_theta1_pid_slow,
/// iae_theta1_pid_fig6 (rad s), iae_r_theta1, iae_r_theta1_fig6 (rad s), sink, sink_fig6 (rad).
std::vector<ClaimVerdict> judge_fig7_slower_model(const SimulationResult* pid_strict,
                                                  const SimulationResult* pid_slow,
                                                  const SimulationResult* type1_fig6,
                                                  const SimulationResult* type2_fig6,
                                                  const SimulationResult* type1,
                                                  const SimulationResult* type2);

/// Fig. 8: both controllers are insensitive to large velocity noise; one verdict per controller
/// (type 1, type 2). With the ratio noisy / noise-free IAE θ1 (Fig. 8 / Fig. 5): reproduced when
/// below 1.5, partly below 3. Numbers: iae_theta1_clean, iae_theta1_noisy (rad s), ratio.
std::vector<ClaimVerdict> judge_fig8_noise(const SimulationResult* type1_clean,
                                           const SimulationResult* type1_noisy,
                                           const SimulationResult* type2_clean,
                                           const SimulationResult* type2_noisy);

/// Fig. 9(a)–(d) for one controller `kind` (type 1 or 2): with ε = ε0 = 0 the gains K_F wind
/// up; ε = ε0 = 0.1 suppresses it. Wind-up: the ε 0 run's ‖K_F‖ slope over the last third is
/// positive and its final integrator part is above 2x the ε 0.1 run's; suppressed: the ε 0.1
/// slope is below 0.3x the ε 0 slope. Reproduced when both, partly when one. Numbers:
/// slope_eps0, slope_eps01 (1/s), kf_final_eps0, kf_final_eps01, kf_integrator_eps0,
/// kf_integrator_eps01.
ClaimVerdict judge_fig9_windup(ControllerKind kind, const SimulationResult* eps0,
                               const SimulationResult* eps01);

/// Band of the gain settle time: each entry of K within this fraction of ‖K(T)‖_F of its final
/// value (a per-entry relative band would demand an arbitrarily tight band of entries near 0).
constexpr double kGainSettleBand = 0.05;

/// The latest settle time (settle_time, sim/metrics.h) over the entries of the recorded K_P
/// (`which` = 0), K_F (1) or K_F's integrator part (2), with band kGainSettleBand ‖K(T)‖_F, s;
/// NaN without the gains.
double gain_settle_time(const SimulationResult& result, int which,
                        double band_fraction = kGainSettleBand);

/// The wider band of judge_gain_settling's "partly": a gain that settles into a stationary but
/// noise-driven fluctuation stays within this fraction of ‖K(T)‖_F, not within 5 %.
constexpr double kGainSettleWideBand = 0.25;

/// Section IV-E after Fig. 9: "ε0 = ε = 0.1 ensures the adaptive gains settle within ~20 s",
/// on the ε = ε0 = 0.1 run of `kind`. Judged on the integrator part of K_F (the adapted part;
/// the proportional parts of K_P and K_F follow the noise instantaneously and are quoted):
/// reproduced when every entry settles (gain_settle_time) by 25 s; partly when it does so in the
/// wide band (kGainSettleWideBand) or in the 5 % band by 40 s; else not reproduced. Numbers:
/// settle_kf_integrator, settle_kf_integrator_wide, settle_kf, settle_kp, duration (s).
ClaimVerdict judge_gain_settling(ControllerKind kind, const SimulationResult* eps01);

}  // namespace ermcsi
