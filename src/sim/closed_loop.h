// Internal: the closed-loop model (const once built) and the per-run context (segment data and
// workspaces) used by the simulator. The state indices are StateLayout's (state_layout.h).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <memory>
#include <vector>

#include "ermcsi/sim/closed_loop_spec.h"
#include "ermcsi/sim/simulator.h"
#include "ermcsi/sim/state_layout.h"

namespace ermcsi {

struct ClosedLoopModel {
  RobotModel robot;
  Eigen::MatrixXd Abar, Bbar, CE;
  std::shared_ptr<const Controller> controller;
  ReferenceSignal reference;
  NoiseSequence noise;
  std::vector<double> limits;          ///< torque limits in force, N m (inf = none)
  std::vector<double> lower, upper;    ///< joint position limits, rad (±inf = none)
  std::vector<double> theta0, dtheta0;
  /// θ̄(0): the scenario's q0, kept apart from theta0 so a perturbed θ(0) (the sensitivity
  /// check) moves the arm, not the reference model.
  std::vector<double> theta_bar0;
  StateLayout layout;
  int m = 0;        ///< joints (layout.dof())
  int mn = 0;       ///< size of x and of x̄ (2m)
  int ny = 0;       ///< layout.size()
  double duration = 0.0;
  double sample_period = 0.0;  ///< 0 = continuous controller

  /// `spec` must have passed ClosedLoopSpec::Validate().
  static Expected<ClosedLoopModel> build(const ClosedLoopSpec& spec,
                                         const SimulatorOptions& options);
  void initial_state(double* y) const;
  std::vector<double> absolute_tolerances(const SimulatorOptions& options) const;
  /// Sorted restart times in (0, duration): reference edges, noise holds, sample instants.
  std::vector<double> breakpoints(double sample_rate) const;
};

/// Mutable per-run data: the current segment's constants and scratch buffers.
class ClosedLoopRun {
 public:
  explicit ClosedLoopRun(const ClosedLoopModel& m);

  const ClosedLoopModel* model;

  /// Sets the segment constants for [a, b): noise interval, piecewise-constant reference values,
  /// and in sampled-data mode the held measurement and torque (when a is a sample instant).
  void begin_segment(double a, double b, const double* y);
  /// r(t) with the segment's value for the piecewise-constant joints.
  void reference(double t, double* r) const;
  /// The controller's view of the plant state (noise added, or the held sample).
  void measure(const double* y, double* x_meas) const;
  /// Commanded torque at (t, y) (held in sampled-data mode).
  void command(double t, const double* y, double* u);
  void rhs(double t, const double* y, double* ydot);
  /// Dense ∂f/∂y, ny x ny (column-major map).
  void jacobian(double t, const double* y, Eigen::Map<Eigen::MatrixXd> J);

  /// Saturation events (SimulatorOptions::saturation_events). The applied torque sat(u_i) =
  /// clamp(u_i, −u_Li, u_Li) has kinks at |u_i| = u_Li; a BDF step across one loses its order,
  /// and the error made there is what set the tight default rtol. While locked, joint i's
  /// torque is taken on a fixed branch b_i ∈ {−1, 0, +1} (−u_Li, u_i, +u_Li) whatever u_i is,
  /// so the right-hand side is smooth inside a segment; the simulator finds the roots of
  /// saturation_roots() with CVODE, moves the branch there (apply_saturation_roots) and
  /// restarts. Not in sampled-data mode (u is held, so there is no kink inside a segment).
  void lock_saturation(bool on);
  /// Sets every branch from u(t, y): −1 below −u_Li, +1 above u_Li, else 0.
  void sync_saturation(double t, const double* y);
  /// 2 per joint with a finite limit: u_i − u_Li and u_i + u_Li.
  int num_saturation_roots() const { return 2 * static_cast<int>(root_joint_.size()); }
  void saturation_roots(double t, const double* y, double* g);
  /// CVODE's root directions (CVodeGetRootInfo): u_i − u_Li rising enters +u_Li, falling leaves
  /// it; u_i + u_Li falling enters −u_Li, rising leaves it. Returns how many branches moved.
  int apply_saturation_roots(const int* roots_found);
  /// After apply_saturation_roots: a branch that u(t, y) puts clearly on the other side of a
  /// surface (by more than 1e-3 u_Li) is set from u.
  void resync_saturation(double t, const double* y);
  /// Branch b_i (0 when unlocked).
  int saturation_branch(int i) const { return locked_ ? branch_[static_cast<size_t>(i)] : 0; }

 private:
  /// The applied torque of joint i for the command u: the locked branch, or sat(u).
  double applied(size_t i, double u) const {
    const double lim = model->limits[i];
    if (!locked_) return std::clamp(u, -lim, lim);
    return branch_[i] == 0 ? u : branch_[i] * lim;
  }
  /// The arm rows of ∂f/∂y at the q_, v_, ua_, sat_ that jacobian() has just set.
  void plant_jacobian(Eigen::Map<Eigen::MatrixXd>& J);
  /// Zeroes the entries of J that jacobian() adds to or leaves alone.
  void zero_unassigned(Eigen::Map<Eigen::MatrixXd>& J) const;
  long noise_k_ = 0;
  std::unique_ptr<RobotDynamics> dyn_;
  std::vector<double> r_seg_;
  std::vector<bool> piecewise_;
  bool holding_ = false;
  std::vector<double> held_x_, held_u_;
  std::vector<double> xm_, r_, u_, ua_, acc_, acc2_, q_, v_, sat_;
  Eigen::MatrixXd M_, G_, Gx_, Gb_, Gc_;  // mass matrix, M⁻¹ diag(sat'), G ∂u/∂(x, x̄, c)
  ControllerJacobian cj_;
  bool locked_ = false;
  std::vector<int> branch_;       ///< per joint, −1 / 0 / +1
  std::vector<int> root_joint_;   ///< joints with a finite torque limit
  std::vector<double> u_root_;
};

/// Accumulates the Metrics of issue 4 from accepted steps and grid samples.
///
/// The integral metrics use the step end points only, so they cost no interpolation and no extra
/// controller evaluation: IAE, ISE and ITAE by the end-corrected trapezoid rule
/// h/2 (f0 + f1) + h²/12 (f0' − f1') (fourth order, like two-point Gauss, because ė = dθ̄/dt − θ̇
/// is part of the state), the control effort and the saturated time by the trapezoid rule (their
/// integrands involve u, whose derivative is not at hand).
class MetricsAccumulator {
 public:
  MetricsAccumulator(const ClosedLoopModel& model, Trajectory* trajectory);
  /// The left end of the next step: at t = 0 and after every restart (the segment's constants —
  /// noise, reference, held torque — apply from here, so u may jump).
  void begin_segment(ClosedLoopRun& run, double t, const double* y);
  /// An accepted step ending at (t, y): integrals over the step, peaks and sink at its end.
  void step(ClosedLoopRun& run, double t, const double* y);
  /// Room for `samples` output-grid samples in the trajectory (none without one).
  void reserve(long samples);
  /// An output-grid sample: gain norms, slope data, the trajectory.
  void sample(ClosedLoopRun& run, double t, const double* y);
  Metrics finish(ClosedLoopRun& run, const double* y);

 private:
  // Integrands and their time derivatives at one point.
  struct Point {
    double t = 0.0;
    std::vector<double> abs_e, dabs_e, e2, de2, effort, saturated, outside;
  };
  void evaluate(ClosedLoopRun& run, double t, const double* y, Point* p);
  /// The trajectory's sample at (t, y), with the gains sample() has just put in gains_.
  void record(ClosedLoopRun& run, double t, const double* y);
  void peaks(const Point& p, const double* y);
  /// How far θ_i lies outside its position limits, rad (0 inside).
  double position_excess(int i, const double* y) const;
  const ClosedLoopModel& model_;
  Point left_, right_;
  Trajectory* traj_;
  Metrics m_;
  std::vector<double> sat_time_, outside_time_;
  std::vector<ActuatorChatter> chatter_;  // per joint: torque variation and limit switches
  std::vector<double> slope_t_, slope_y_;
  std::vector<double> u_, r_, xm_;
  std::vector<GainMatrix> gains_;  // the controller's gains at the last sample
};

}  // namespace ermcsi
