// Internal: the closed-loop model (const once built) and the per-run context (segment data and
// workspaces) used by the simulator. State layout y = [x (plant, interleaved θ_i, θ̇_i; mn) |
// x̄ (reference model; mn) | c (controller; nc)], with the controller's adaptive-gain filter
// states last, so that y[0, core_size) is the "core" of the Schur-complement solve.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "ermcsi/sim/simulator.h"

namespace ermcsi {

struct ClosedLoopModel {
  PlanarArm arm;
  Eigen::MatrixXd Abar, Bbar, CE;
  std::shared_ptr<const Controller> controller;
  ReferenceSignal reference;
  NoiseSequence noise;
  std::vector<double> limits;
  std::vector<double> theta0, dtheta0;
  std::vector<StateBlock> blocks;
  int m = 0, mn = 0, nc = 0, ny = 0;
  int core_size = 0;  ///< states before the first gain-filter state
  double duration = 0.0;
  double sample_period = 0.0;  ///< 0 = continuous controller

  static Expected<ClosedLoopModel> build(const Scenario& scenario, const ControllerSpec& spec,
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

 private:
  long noise_k_ = 0;
  std::vector<double> r_seg_;
  std::vector<bool> piecewise_;
  bool holding_ = false;
  std::vector<double> held_x_, held_u_;
  std::vector<double> xm_, r_, u_, ua_, acc_, acc2_, xp_;
  ControllerJacobian cj_;
};

/// Accumulates the Metrics of issue 4 from accepted steps, quadrature points and grid samples.
class MetricsAccumulator {
 public:
  MetricsAccumulator(const ClosedLoopModel& model, Trajectory* trajectory);
  void start(ClosedLoopRun& run, const double* y);
  /// Adds weight·integrand(t, y) to the integral metrics.
  void quadrature(ClosedLoopRun& run, double t, const double* y, double weight);
  /// Peaks and sink at an accepted step.
  void step(ClosedLoopRun& run, double t, const double* y);
  /// An output-grid sample: gain norms, slope data, the trajectory.
  void sample(ClosedLoopRun& run, double t, const double* y);
  Metrics finish(ClosedLoopRun& run, const double* y);

 private:
  void peaks(ClosedLoopRun& run, double t, const double* y);
  const ClosedLoopModel& model_;
  Trajectory* traj_;
  Metrics m_;
  std::vector<double> sat_time_;
  std::vector<double> slope_t_, slope_y_;
  std::vector<double> u_, r_, xm_;
};

}  // namespace ermcsi
