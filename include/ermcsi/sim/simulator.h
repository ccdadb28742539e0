// The closed-loop simulator: plant (eq. (5), section IV-A), reference model (eq. (6)) and
// controller integrated together with SUNDIALS CVODE (BDF, Newton, analytic Jacobian), restarted
// at every reference discontinuity, noise breakpoint and controller sample instant.
//
// Thread-safe and deterministic: every call builds its own models and its own SUNDIALS context;
// no globals. Callers (the tuner) may run many simulate() calls concurrently.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/closed_loop_spec.h"
#include "ermcsi/sim/controllers.h"
#include "ermcsi/sim/metrics.h"
#include "ermcsi/sim/scenario.h"

namespace ermcsi {

enum class JacobianMode {
  kAnalytic,          ///< our closed-form ∂f/∂y (default)
  kFiniteDifference,  ///< CVODE's difference quotients (slow; for cross-checking)
};

enum class LinearSolverKind {
  kSchur,         ///< our Eigen solver with a Schur complement on the gain-filter block (default)
  kEigenDense,    ///< our Eigen dense LU of the whole Newton matrix
  kSundialsDense, ///< SUNDIALS' dense matrix and LU (stock CVODE)
};

struct SimulatorOptions {
  /// Relative tolerance of CVODE, (0, 1e-2]. Default 1e-12. On the strict-limit scenarios the
  /// error is made where a joint enters saturation (a kink in the RHS): its timing error becomes
  /// a velocity error that the open-loop saturated arm carries ballistically until the next
  /// reference edge. Measured against 100x tighter runs over 20 s (paper-strict,
  /// paper-strict-slow; type 1, type 2, γ = 0.04): rtol 1e-10 with atols 1e-13/1e-11/1e-14 gives
  /// 2e-5…3e-4 rad, rtol 1e-11 with the defaults below up to 3.6e-6, rtol 1e-12 with them at most
  /// 4.5e-7 rad (paper-strict, type 2, t = 1.51 s). Looser is not faster (chattering).
  double rtol = 1e-12;
  /// Absolute tolerances per state group. The control law reacts to x_PE = x̄ − x, which is
  /// 1e-4…1e-3 while tracking and multiplied by β ~ 1e9, so θ, θ̇ and x_FE need absolute
  /// tolerances far below their own size; near θ = 0 and at the saturation switches they decide
  /// the accuracy (at rtol 1e-12, 10x looser ones leave paper-strict-slow type 1 at 7.2e-7 rad;
  /// 10x tighter ones cost 23 % more steps on paper-normal). The gain states (1e4…1e6) need no
  /// tighter atol: 1e-4 or 1e-6 measured no better than 1e-2.
  double atol_angle = 1e-14;      ///< absolute tolerance of θ and θ̄, rad, (0, inf)
  double atol_velocity = 1e-12;   ///< of θ̇ and dθ̄/dt, rad/s, (0, inf)
  double atol_error_state = 1e-15;  ///< of x_FE / x_I / PID integral, rad s, (0, inf)
  double atol_gain = 1e-2;        ///< of the adaptive-gain filter states (gain units), (0, inf)
  /// Locate the saturation switches |u_i| = u_Li as events (CVODE root finding), restart the
  /// integrator there and integrate each segment with the torque on a fixed branch (−u_Li, u_i
  /// or +u_Li), so that no step crosses the kink of sat(·) (the only switching surface of the
  /// paper's controllers: the noise clip acts on the held noise samples, not on the state, and
  /// the PID anti-windup switches on the same surface). Continuous-time controllers only (a
  /// sampled controller holds u, so it has no kink inside a segment; the option is then
  /// ignored). Off by default, because measured it is not faster at the ≤ 1e-6 rad target
  /// (bench_saturation_events; errors against a run without events at rtol and atols / 100,
  /// every paper scenario × type 1, type 2 γ 0.01 / 0.04, PID, 20 s; paper-windup 60 s):
  ///  - at rtol 1e-12 it saves 0.1–10 % of the steps (157,608 → 151,095 on paper-normal type
  ///    2) for 36–8,192 events per run, and the root function (one controller evaluation per
  ///    step) eats that: wall time equal within the load's noise. The step count is set by the
  ///    stiff gain dynamics at this rtol, not by the kinks.
  ///  - the error stays ≤ 1e-6 rad except paper-normal type 2 γ 0.04: 1.4e-5 (1.1e-7 without).
  ///    That run amplifies small timing differences of its relay-like switching (u_cmd sweeps
  ///    ±u_L within 1e-7 s); at rtol 1e-14 the two methods agree to 1.9e-8 rad.
  ///  - at rtol 1e-11 it fails on γ 0.04 (1.7e-6 paper-strict, 8.5e-6 paper-normal), so the
  ///    looser rtol that was the point of the events is not available for every controller.
  /// Where it does help: loose tolerances on the strict scenarios, e.g. paper-strict-slow at
  /// rtol 1e-10: type 1 2.9e-4 → 4.2e-8 rad, type 2 6.9e-6 → 7.8e-8 rad (4–10 % fewer steps).
  /// (Measured with CVODE's Newton factor 0.1. At the default 0.01 the noise-free picture is the
  /// same, 2–7 % fewer steps; on paper-noise and paper-windup events save 4–10 % of the steps,
  /// and type 2 γ 0.04 improves from 3e-6 to 1.6e-7 rad: worth turning on there. README.)
  bool saturation_events = false;
  /// Safety factor of CVODE's Newton iteration (CVodeSetNonlinConvCoef), (0, 1]: the iteration
  /// stops once its error estimate is below this fraction of the local error tolerance. CVODE's
  /// own default is 0.1; at rtol 1e-12 the iteration error it leaves spoils the local error
  /// estimates (10,292 error-test failures on paper-normal type 2), and 0.01 halves those
  /// failures. Measured over rtol ∈ {0.8, 0.9, 1, 1.1, 1.25}·1e-12 on paper-normal, paper-strict
  /// and paper-strict-slow × type 1, type 2 γ 0.01 / 0.04 and the PID, each against its run at
  /// rtol and atols / 100 (README, simulator section): 0.01 takes 39 % fewer steps on type 1,
  /// 12–17 % on type 2 γ 0.01, 31 % on γ 0.04 and as many on the PID, and its largest error is
  /// equal or smaller (type 1 on paper-strict: 2.0e-7 → 2.3e-9 rad), except paper-normal type 2
  /// γ 0.04, which misses 1e-6 rad at either value (3.5e-5 / 3.6e-5 rad: that run amplifies a
  /// 1e-10 rad change of θ1(0) about 860-fold). Tighter than 0.01 costs Newton iterations (0.003:
  /// 10 % more RHS evaluations for 2 % fewer steps).
  double newton_convergence_coefficient = 0.01;
  JacobianMode jacobian = JacobianMode::kAnalytic;
  LinearSolverKind linear_solver = LinearSolverKind::kSchur;
  /// Controller sample rate, Hz; 0 = continuous-time controller. Sampled-data mode holds the
  /// measurement and u between samples (zero-order hold); rate · duration must be an integer.
  double sample_rate = 0.0;
  /// Wall-time limit per run, s; 0 = none. Reaching it ends the run with ErrorCode::kTimeLimit.
  double max_wall_seconds = 0.0;
  /// Divergence: |θ_i| or |θ̇_i| above these ends the run with kNumericalFailure and the time t.
  double divergence_angle = 1e3;      ///< rad, (0, inf)
  double divergence_velocity = 1e5;   ///< rad/s, (0, inf)
  long max_steps = 50000000;          ///< internal steps per run, [1, inf)
  /// Keep the 1 ms trajectory (SimulationResult::trajectory). The tuner turns it off.
  bool record_trajectory = true;
  double output_interval = 1e-3;      ///< trajectory / convergence grid, s, (0, duration]
  /// Model-following residuals θ̄_i − θ_i at t = k·residual_interval, k = 1..K (for least
  /// squares in the tuner); 0 = none.
  double residual_interval = 0.0;
  /// Rerun at rtol and all atol divided by convergence_factor and report the largest θ difference
  /// on the output grid (SimulationResult::convergence_error).
  bool check_convergence = false;
  double convergence_factor = 100.0;  ///< (1, 1e6]
  /// Rerun with θ_1(0) moved by sensitivity_perturbation and report the largest θ difference
  /// (SimulationResult::sensitivity_error). With check_convergence both the perturbed and the
  /// unperturbed run use the tighter tolerances, so the difference is the dynamics' response to
  /// the perturbation, not the default run's own error; without it the perturbed run uses these
  /// tolerances and is compared with the run itself (its error is then a floor). A convergence
  /// error that tighter tolerances do not remove but that a perturbation far below it
  /// reproduces is a property of the dynamics (sensitive dependence on rounding-sized
  /// perturbations), not of the solver.
  bool check_sensitivity = false;
  double sensitivity_perturbation = 1e-10;  ///< rad, (0, 1e-3]

  Status Validate() const;
};

/// The sampled time series (only when SimulatorOptions::record_trajectory).
struct Trajectory {
  std::vector<double> t;                       ///< s, output grid
  std::vector<Eigen::VectorXd> r, theta_bar, theta, dtheta, u_cmd, u;  ///< per sample, m
  std::vector<Eigen::VectorXd> kf;  ///< K_F-like gain entries, row-major (KF_i_j), per sample
  std::vector<Eigen::VectorXd> kp;  ///< K_P-like gain entries, row-major, per sample
  /// The strictly proper (integrator-like) part of K_F, row-major, per sample: what winds up.
  std::vector<Eigen::VectorXd> kf_dynamic;
  int kf_rows = 0, kf_cols = 0, kp_rows = 0, kp_cols = 0;
};

/// How a run ended. Every kind but kCompleted leaves a result with the metrics up to final_time.
enum class Termination {
  kCompleted,      ///< reached the scenario's duration
  kDiverged,       ///< a state left the divergence bounds, became non-finite, or CVODE failed
  kStepLimit,      ///< SimulatorOptions::max_steps reached
  kWallTimeLimit,  ///< SimulatorOptions::max_wall_seconds reached
};
std::string to_string(Termination t);  ///< "completed", "diverged", "step limit", "wall-time limit"

/// One saturation switch located as an event (SimulatorOptions::saturation_events).
struct SaturationSwitch {
  double t = 0.0;  ///< s
  int joint = 0;   ///< 0-based
  int branch = 0;  ///< the torque from t on: −1 at −u_L, 0 linear (u), +1 at +u_L
};

struct SimulationResult {
  std::string scenario, controller, robot;
  Termination termination = Termination::kCompleted;
  /// Why the run ended early, one line with the time ("|theta3| = 1.2e3 rad exceeds 1e3 at
  /// t = 0.42 s"); empty when completed.
  std::string termination_detail;
  Metrics metrics;
  SolverStats solver;
  Trajectory trajectory;
  /// θ̄ − θ at the residual grid, joint-major: residuals[i * K + k] (K = samples per joint).
  std::vector<double> residuals;
  double final_time = 0.0;
  /// The located saturation switches in time order (empty without saturation events).
  std::vector<SaturationSwitch> saturation_switches;
  /// Largest |θ − θ_tight| over the output grid when check_convergence, rad; negative otherwise.
  double convergence_error = -1.0;
  SolverStats convergence_solver;  ///< the tighter run's statistics
  /// Largest |θ − θ_perturbed| over the output grid when check_sensitivity, rad; negative
  /// otherwise.
  double sensitivity_error = -1.0;

  bool completed() const { return termination == Termination::kCompleted; }
  /// Ok when completed; else the error a caller that needs a whole run reports:
  /// kNumericalFailure ("simulation diverged at t = …") or kTimeLimit ("too slow: …").
  Status outcome() const;
  std::string BriefReport() const;
  std::string FullReport() const;
};

/// Validates all input (spec, options) before any work, builds the closed loop of the given
/// robot, design and controller, and integrates it over [0, duration]. A run that diverges or hits
/// a limit is a result with its Termination and time (result.outcome() turns it into an error).
/// Errors: kInvalidInput (bad field); kNumericalFailure when a convergence or sensitivity rerun
/// fails.
Expected<SimulationResult> simulate(const ClosedLoopSpec& spec, const SimulatorOptions& options);

/// simulate(paper_closed_loop(scenario, controller), options): the paper's arm and design.
Expected<SimulationResult> simulate_paper(const Scenario& scenario,
                                          const ControllerSpec& controller,
                                          const SimulatorOptions& options);

}  // namespace ermcsi
