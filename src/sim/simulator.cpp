#include "ermcsi/sim/simulator.h"

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"
#include "sim/closed_loop.h"
#include "sim/eigen_linear_solver.h"
#include "sim/fast_serial_vector.h"

namespace ermcsi {

Status SimulatorOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(require_in_range("rtol", rtol, 0.0, 1e-2, true, false));
  ERMCSI_RETURN_IF_ERROR(require_greater("atol_angle", atol_angle, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("atol_velocity", atol_velocity, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("atol_error_state", atol_error_state, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("atol_gain", atol_gain, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("newton_convergence_coefficient",
                                          newton_convergence_coefficient, 0.0, 1.0, true, false));
  ERMCSI_RETURN_IF_ERROR(require_in_range("sample_rate", sample_rate, 0.0, 1e9));
  ERMCSI_RETURN_IF_ERROR(require_in_range("max_wall_seconds", max_wall_seconds, 0.0, 1e9));
  ERMCSI_RETURN_IF_ERROR(require_greater("divergence_angle", divergence_angle, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_greater("divergence_velocity", divergence_velocity, 0.0));
  if (max_steps < 1)
    return invalid_input(fmt::format("max_steps: value {} is outside the allowed range [1, inf)",
                                     max_steps));
  ERMCSI_RETURN_IF_ERROR(require_greater("output_interval", output_interval, 0.0));
  ERMCSI_RETURN_IF_ERROR(require_in_range("residual_interval", residual_interval, 0.0, 1e9));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range("convergence_factor", convergence_factor, 1.0, 1e6, true, false));
  ERMCSI_RETURN_IF_ERROR(require_in_range("sensitivity_perturbation", sensitivity_perturbation,
                                          0.0, 1e-3, true, false));
  if (check_convergence && rtol / convergence_factor < 1e-15)
    return invalid_input(fmt::format(
        "rtol: {} / convergence factor {} = {} is below 1e-15, too tight for double precision",
        format_number(rtol), format_number(convergence_factor),
        format_number(rtol / convergence_factor)));
  return Status::Ok();
}

namespace {

using Clock = std::chrono::steady_clock;

// The options that depend on the scenario's duration.
Status check_against_duration(const SimulatorOptions& options, double duration) {
  if (options.output_interval > duration)
    return invalid_input(fmt::format(
        "output_interval: value {} s is outside the allowed range (0, duration = {} s]",
        format_number(options.output_interval), format_number(duration)));
  if (options.sample_rate > 0.0) {
    const double samples = options.sample_rate * duration;
    if (std::abs(samples - std::round(samples)) > 1e-9 * std::max(1.0, samples))
      return invalid_input(fmt::format(
          "sample_rate: {} Hz does not divide the run of {} s (rate x duration = {} must be an "
          "integer)",
          format_number(options.sample_rate), format_number(duration), format_number(samples)));
    if (samples > limits::kMaxSamples)
      return invalid_input(
          fmt::format("sample_rate: {} Hz gives {} samples; at most {} are allowed{}",
                      format_number(options.sample_rate), format_number(samples),
                      format_number(limits::kMaxSamples), limits::raise_hint("kMaxSamples")));
  }
  return Status::Ok();
}

// RAII owners of the SUNDIALS objects of one run.
struct Sundials {
  SUNContext ctx = nullptr;
  void* cvode = nullptr;
  N_Vector y = nullptr, tmp = nullptr, atol = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  std::string last_error;
  ~Sundials() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (tmp) N_VDestroy(tmp);
    if (atol) N_VDestroy(atol);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void error_handler(int, const char*, const char* function, char* msg, void* data) {
  static_cast<Sundials*>(data)->last_error = fmt::format("{}: {}", function, msg);
}

int rhs_fn(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* run = static_cast<ClosedLoopRun*>(data);
  run->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  for (int i = 0, n = run->model->ny; i < n; ++i)
    if (!std::isfinite(NV_Ith_S(ydot, i))) return 1;  // recoverable: CVODE retries smaller
  return 0;
}

int jac_fn(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
           N_Vector) {
  auto* run = static_cast<ClosedLoopRun*>(data);
  const int n = run->model->ny;
  Eigen::Map<Eigen::MatrixXd> Jm(SUNDenseMatrix_Data(J), n, n);  // column-major, like Eigen
  run->jacobian(t, N_VGetArrayPointer(y), Jm);
  return 0;
}

int eigen_jac_fn(realtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                 N_Vector) {
  auto* run = static_cast<ClosedLoopRun*>(data);
  const int n = run->model->ny;
  run->jacobian(t, N_VGetArrayPointer(y),
               Eigen::Map<Eigen::MatrixXd>(eigen_matrix_jacobian_storage(J), n, n));
  return 0;
}

int root_fn(realtype t, N_Vector y, realtype* g, void* data) {
  static_cast<ClosedLoopRun*>(data)->saturation_roots(t, N_VGetArrayPointer(y), g);
  return 0;
}

// Why the accepted state y at t counts as diverged; empty if it does not.
std::string divergence(const StateLayout& L, const SimulatorOptions& opt, const double* y,
                       double t) {
  for (int i = 0; i < L.size(); ++i)
    if (!std::isfinite(y[i]))
      return fmt::format("simulation diverged at t = {:.9g} s: state {} is not finite", t, i + 1);
  for (int i = 0; i < L.dof(); ++i) {
    if (std::abs(y[L.theta(i)]) > opt.divergence_angle)
      return fmt::format("simulation diverged at t = {:.9g} s: |theta{}| = {:.6g} rad exceeds {:.6g}",
                         t, i + 1, std::abs(y[L.theta(i)]), opt.divergence_angle);
    if (std::abs(y[L.dtheta(i)]) > opt.divergence_velocity)
      return fmt::format(
          "simulation diverged at t = {:.9g} s: |dtheta{}| = {:.6g} rad/s exceeds {:.6g}", t,
          i + 1, std::abs(y[L.dtheta(i)]), opt.divergence_velocity);
  }
  return {};
}

// Adds one integration segment's CVODE counters (they restart with every CVodeReInit).
void add_segment_stats(void* cvode, SolverStats* st) {
  long v = 0;
  CVodeGetNumSteps(cvode, &v);
  st->steps += v;
  CVodeGetNumRhsEvals(cvode, &v);
  st->rhs_evaluations += v;
  CVodeGetNumJacEvals(cvode, &v);
  st->jacobian_evaluations += v;
  CVodeGetNumLinRhsEvals(cvode, &v);
  st->rhs_evaluations += v;
  CVodeGetNumLinSolvSetups(cvode, &v);
  st->linear_setups += v;
  CVodeGetNumErrTestFails(cvode, &v);
  st->error_test_failures += v;
  CVodeGetNumNonlinSolvConvFails(cvode, &v);
  st->nonlinear_failures += v;
}

struct GridCursor {
  double dt = 0.0;
  long next = 0, count = 0;  // samples k = first..count-1 at t = k·dt
  double time(long k) const { return static_cast<double>(k) * dt; }
};

// One integration with fixed options. Fills result (metrics, trajectory, residuals) and returns
// the θ samples on the output grid for the convergence check.
Status integrate(const ClosedLoopModel& model, const SimulatorOptions& opt,
                 SimulationResult* result, std::vector<double>* theta_grid) {
  const auto wall_start = Clock::now();
  const StateLayout& L = model.layout;
  const int ny = model.ny, m = model.m;
  const double T = model.duration;
  ClosedLoopRun run(model);

  Sundials s;
  if (SUNContext_Create(nullptr, &s.ctx) != 0)
    return numerical_failure("simulator: could not create the SUNDIALS context");
  s.y = N_VNew_Serial(ny, s.ctx);
  s.tmp = N_VNew_Serial(ny, s.ctx);
  s.atol = N_VNew_Serial(ny, s.ctx);
  if (!s.y || !s.tmp || !s.atol) return numerical_failure("simulator: out of memory");
  // CVODE clones y for all its internal vectors, so they inherit the compiled kernels.
  for (N_Vector v : {s.y, s.tmp, s.atol}) install_fast_serial_ops(v);
  double* y = N_VGetArrayPointer(s.y);
  model.initial_state(y);
  const std::vector<double> atol = model.absolute_tolerances(opt);
  for (int i = 0; i < ny; ++i) NV_Ith_S(s.atol, i) = atol[static_cast<size_t>(i)];

  s.cvode = CVodeCreate(CV_BDF, s.ctx);
  if (!s.cvode) return numerical_failure("simulator: CVodeCreate failed");
  CVodeSetErrHandlerFn(s.cvode, error_handler, &s);
  if (CVodeInit(s.cvode, rhs_fn, 0.0, s.y) != CV_SUCCESS ||
      CVodeSVtolerances(s.cvode, opt.rtol, s.atol) != CV_SUCCESS ||
      CVodeSetUserData(s.cvode, &run) != CV_SUCCESS)
    return numerical_failure("simulator: CVODE setup failed: " + s.last_error);
  CVodeSetMaxNumSteps(s.cvode, -1);  // we count steps ourselves (one-step mode)
  CVodeSetMaxErrTestFails(s.cvode, 20);
  CVodeSetMaxConvFails(s.cvode, 50);
  CVodeSetMaxHnilWarns(s.cvode, -1);
  CVodeSetNonlinConvCoef(s.cvode, opt.newton_convergence_coefficient);
  if (opt.linear_solver == LinearSolverKind::kSundialsDense) {
    s.A = SUNDenseMatrix(ny, ny, s.ctx);
    s.LS = SUNLinSol_Dense(s.y, s.A, s.ctx);
  } else {
    const bool schur = opt.linear_solver == LinearSolverKind::kSchur && L.core_size() < ny;
    std::vector<int> blocks;
    if (schur)
      for (const StateBlock& b : L.controller_blocks())
        if (b.gain)
          for (int k = 0; k < b.size; k += b.filter_order) blocks.push_back(b.filter_order);
    s.A = make_eigen_matrix(ny, s.ctx);
    s.LS = make_eigen_linear_solver(ny, schur ? L.core_size() : ny, blocks, s.ctx);
  }
  if (!s.A || !s.LS || CVodeSetLinearSolver(s.cvode, s.LS, s.A) != CV_SUCCESS)
    return numerical_failure("simulator: linear solver setup failed: " + s.last_error);
  if (opt.jacobian == JacobianMode::kAnalytic) {
    if (opt.linear_solver == LinearSolverKind::kSundialsDense)
      CVodeSetJacFn(s.cvode, jac_fn);
    else
      CVodeSetJacFn(s.cvode, eigen_jac_fn);
  } else if (opt.linear_solver != LinearSolverKind::kSundialsDense) {
    return invalid_input("jacobian: finite differences need the SUNDIALS dense linear solver");
  }

  const bool events = opt.saturation_events && model.sample_period == 0.0 &&
                      run.num_saturation_roots() > 0;
  std::vector<int> roots_found, before(static_cast<size_t>(m));
  if (events) {
    run.lock_saturation(true);
    roots_found.assign(static_cast<size_t>(run.num_saturation_roots()), 0);
    if (CVodeRootInit(s.cvode, run.num_saturation_roots(), root_fn) != CV_SUCCESS)
      return numerical_failure("simulator: CVodeRootInit failed: " + s.last_error);
  }

  // Segments between breakpoints: reference edges, noise holds, controller samples.
  std::vector<double> bps = model.breakpoints(opt.sample_rate);
  bps.push_back(T);

  GridCursor out{opt.output_interval, 0, static_cast<long>(std::floor(T / opt.output_interval + 1e-9)) + 1};
  GridCursor res{opt.residual_interval, 1, 0};
  if (opt.residual_interval > 0.0)
    res.count = static_cast<long>(std::floor(T / opt.residual_interval + 1e-9)) + 1;
  const long nres = std::max(0L, res.count - 1);
  result->residuals.assign(static_cast<size_t>(m * nres), 0.0);

  MetricsAccumulator acc(model, opt.record_trajectory ? &result->trajectory : nullptr);
  acc.reserve(out.count);
  if (theta_grid) theta_grid->clear();
  std::vector<double> ytmp(static_cast<size_t>(ny));
  N_Vector vtmp = s.tmp;

  const auto emit_grid = [&](double t_sample, const double* ys) {
    acc.sample(run, t_sample, ys);
    if (theta_grid)
      for (int i = 0; i < m; ++i) theta_grid->push_back(ys[L.theta(i)]);
  };

  SolverStats& st = result->solver;
  double t = 0.0;
  long total_steps = 0;
  const auto stop = [&](Termination why, std::string detail) {
    result->termination = why;
    result->termination_detail = std::move(detail);
  };
  for (size_t seg = 0; seg < bps.size() && result->completed(); ++seg) {
    const double a = t, b = bps[seg];
    if (!(b > a)) continue;
    run.begin_segment(a, b, y);
    run.sync_saturation(a, y);
    acc.begin_segment(run, a, y);
    if (seg == 0) {
      if (out.next == 0) {
        emit_grid(0.0, y);
        out.next = 1;
      }
    } else {
      if (CVodeReInit(s.cvode, a, s.y) != CV_SUCCESS)
        return numerical_failure("simulator: CVodeReInit failed: " + s.last_error);
      ++st.restarts;
    }
    CVodeSetStopTime(s.cvode, b);
    while (t < b) {
      const double t_before = t;
      const int flag = CVode(s.cvode, b, s.y, &t, CV_ONE_STEP);
      if (flag < 0) {
        t = t_before;
        stop(Termination::kDiverged, fmt::format("simulation diverged at t = {:.9g} s: CVODE "
                                                 "error {} ({})", t, flag, s.last_error));
        break;
      }
      ++total_steps;
      const bool root = flag == CV_ROOT_RETURN;
      // Grid samples inside the step: interpolated.
      while (out.next < out.count && out.time(out.next) <= t + 1e-12 * std::max(1.0, t)) {
        const double tk = std::min(out.time(out.next), t);
        CVodeGetDky(s.cvode, tk, 0, vtmp);
        emit_grid(tk, N_VGetArrayPointer(vtmp));
        ++out.next;
      }
      while (res.next < res.count && res.time(res.next) <= t + 1e-12 * std::max(1.0, t)) {
        const double tk = std::min(res.time(res.next), t);
        CVodeGetDky(s.cvode, tk, 0, vtmp);
        const double* ys = N_VGetArrayPointer(vtmp);
        for (int i = 0; i < m; ++i)
          result->residuals[static_cast<size_t>(i * nres + res.next - 1)] =
              ys[L.reference_state(i, 0)] - ys[L.theta(i)];
        ++res.next;
      }
      std::string why = divergence(L, opt, y, t);
      if (!why.empty()) {
        stop(Termination::kDiverged, std::move(why));
        break;
      }
      acc.step(run, t, y);
      if (root && t < b) {
        // A saturation switch at t (y is y(t), interpolated): CVODE has stepped past it on the
        // old branch, so restart from t on the new one.
        CVodeGetRootInfo(s.cvode, roots_found.data());
        for (int i = 0; i < m; ++i) before[static_cast<size_t>(i)] = run.saturation_branch(i);
        run.apply_saturation_roots(roots_found.data());
        run.resync_saturation(t, y);
        for (int i = 0; i < m; ++i)
          if (run.saturation_branch(i) != before[static_cast<size_t>(i)])
            result->saturation_switches.push_back({t, i, run.saturation_branch(i)});
        ++st.saturation_events;
        add_segment_stats(s.cvode, &st);
        if (CVodeReInit(s.cvode, t, s.y) != CV_SUCCESS)
          return numerical_failure("simulator: CVodeReInit failed: " + s.last_error);
        CVodeSetStopTime(s.cvode, b);
      }
      if (total_steps > opt.max_steps) {
        stop(Termination::kStepLimit,
             fmt::format("too slow: {} steps (max_steps) reached at t = {:.9g} s of {} s",
                         opt.max_steps, t, T));
        break;
      }
      if (opt.max_wall_seconds > 0.0 && (total_steps & 63) == 0) {
        const double wall = std::chrono::duration<double>(Clock::now() - wall_start).count();
        if (wall > opt.max_wall_seconds) {
          stop(Termination::kWallTimeLimit,
               fmt::format("too slow: wall-time limit of {} s reached at t = {:.9g} s of {} s "
                           "({} steps)",
                           format_number(opt.max_wall_seconds), t, T, total_steps));
          break;
        }
      }
    }
    add_segment_stats(s.cvode, &st);
  }
  result->final_time = t;
  result->metrics = acc.finish(run, y);
  st.wall_seconds = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return Status::Ok();
}

}  // namespace

Expected<SimulationResult> simulate(const ClosedLoopSpec& spec, const SimulatorOptions& options) {
  ERMCSI_RETURN_IF_ERROR(spec.Validate());
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(check_against_duration(options, spec.scenario.duration));
  auto model = ClosedLoopModel::build(spec, options);
  if (!model) return model.error();

  SimulationResult result;
  result.scenario = spec.scenario.name;
  result.controller = to_string(spec.controller.kind);
  result.robot = spec.robot.name();
  std::vector<double> grid;
  const bool need_grid = options.check_convergence || options.check_sensitivity;
  ERMCSI_RETURN_IF_ERROR(integrate(*model, options, &result, need_grid ? &grid : nullptr));
  if (!result.completed()) return result;  // no reruns of a run that did not finish
  const auto max_difference = [](const std::vector<double>& a, const std::vector<double>& b) {
    double err = 0.0;
    for (size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      err = std::max(err, std::abs(a[i] - b[i]));
    return err;
  };
  // The reruns record nothing but the θ grid; with the convergence check they are the tighter ones.
  SimulatorOptions rerun = options;
  rerun.record_trajectory = false;
  rerun.residual_interval = 0.0;
  rerun.check_convergence = rerun.check_sensitivity = false;
  std::vector<double> grid_fine;
  if (options.check_convergence) {
    const double f = options.convergence_factor;
    rerun.rtol /= f;
    rerun.atol_angle /= f;
    rerun.atol_velocity /= f;
    rerun.atol_error_state /= f;
    rerun.atol_gain /= f;
    if (rerun.max_wall_seconds > 0.0) rerun.max_wall_seconds *= 20.0;
    SimulationResult fine;
    Status st = integrate(*model, rerun, &fine, &grid_fine);
    if (st.ok()) st = fine.outcome();
    if (!st.ok())
      return Error{st.code(), "convergence check (tolerances / " + format_number(f) +
                                  "): " + st.message()};
    result.convergence_error = max_difference(grid, grid_fine);
    result.convergence_solver = fine.solver;
  }
  if (options.check_sensitivity) {
    // With the convergence check, the perturbed run uses the tighter tolerances too and is
    // compared with the tighter run, so that the default run's own error is not mistaken for
    // the perturbation's effect; alone, it is compared with the run itself.
    ClosedLoopModel moved = *model;
    moved.theta0[0] += options.sensitivity_perturbation;
    SimulationResult other;
    std::vector<double> grid_moved;
    Status st = integrate(moved, rerun, &other, &grid_moved);
    if (st.ok()) st = other.outcome();
    if (!st.ok())
      return Error{st.code(), "sensitivity check (theta1(0) + " +
                                  format_number(options.sensitivity_perturbation) +
                                  " rad): " + st.message()};
    result.sensitivity_error =
        max_difference(options.check_convergence ? grid_fine : grid, grid_moved);
  }
  return result;
}

Expected<SimulationResult> simulate_paper(const Scenario& scenario,
                                          const ControllerSpec& controller,
                                          const SimulatorOptions& options) {
  auto spec = paper_closed_loop(scenario, controller);
  if (!spec) return spec.error();
  return simulate(*spec, options);
}

std::string to_string(Termination t) {
  switch (t) {
    case Termination::kCompleted: return "completed";
    case Termination::kDiverged: return "diverged";
    case Termination::kStepLimit: return "step limit";
    case Termination::kWallTimeLimit: return "wall-time limit";
  }
  return "?";
}

Status SimulationResult::outcome() const {
  switch (termination) {
    case Termination::kCompleted: return Status::Ok();
    case Termination::kDiverged: return numerical_failure(termination_detail);
    case Termination::kStepLimit:
    case Termination::kWallTimeLimit: return Error{ErrorCode::kTimeLimit, termination_detail};
  }
  return numerical_failure(termination_detail);
}

std::string SimulationResult::BriefReport() const {
  std::string s = fmt::format("{} / {}{}: ", scenario, controller,
                              robot.empty() ? "" : " / " + robot);
  if (!completed()) s += fmt::format("{} ({}), ", to_string(termination), termination_detail);
  for (size_t i = 0; i < metrics.iae.size(); ++i)
    s += fmt::format("IAE{} {:.4g} rad s, ", i + 1, metrics.iae[i]);
  s += fmt::format("theta1 sink {:.4g} rad, {} steps, {:.3g} s", metrics.max_sink_theta1,
                   solver.steps, solver.wall_seconds);
  if (convergence_error >= 0.0) s += fmt::format(", convergence error {:.3g} rad", convergence_error);
  if (sensitivity_error >= 0.0) s += fmt::format(", sensitivity {:.3g} rad", sensitivity_error);
  return s;
}

std::string SimulationResult::FullReport() const {
  std::string s = BriefReport() + "\n";
  const auto list = [](const std::vector<double>& v) {
    std::string o;
    for (double x : v) o += fmt::format("{}{:.6g}", o.empty() ? "" : ", ", x);
    return o;
  };
  s += fmt::format("  IAE  [{}] rad s\n  ISE  [{}] rad^2 s\n  ITAE [{}] rad s^2\n", list(metrics.iae),
                   list(metrics.ise), list(metrics.itae));
  s += fmt::format("  max |error| [{}] rad\n", list(metrics.max_abs_error));
  s += fmt::format("  peak commanded torque [{}] N m\n  peak applied torque [{}] N m\n",
                   list(metrics.peak_commanded_torque), list(metrics.peak_applied_torque));
  s += fmt::format("  saturated fraction [{}]\n  control effort [{}] N^2 m^2 s\n",
                   list(metrics.saturated_fraction), list(metrics.control_effort));
  if (metrics.has_gains) {
    // MRAC's two gains are those of eq. (3), K - deltaK on x and K_r + deltaK_r on r (the
    // integral part is deltaK_r's), not Er-MCSI's K_P and K_F of eq. (18).
    const bool mrac = controller == to_string(ControllerKind::kMrac);
    const char* kp = mrac ? "|K - deltaK|" : "|K_P|";
    const char* kf = mrac ? "|K_r + deltaK_r|" : "|K_F|";
    s += fmt::format(
        "  {} final {:.6g} max {:.6g}; {} final {:.6g} max {:.6g}; integrator part{} final "
        "{:.6g}; {} slope over last third {:.6g} /s\n",
        kp, metrics.kp_norm_final, metrics.kp_norm_max, kf, metrics.kf_norm_final,
        metrics.kf_norm_max, mrac ? " of deltaK_r" : "", metrics.kf_integrator_norm_final, kf,
        metrics.kf_norm_slope_last_third);
  }
  s += fmt::format(
      "  solver: {} steps, {} RHS evaluations, {} Jacobians, {} linear-solver setups, {} error-test "
      "and {} nonlinear failures, {} restarts, {} saturation events, {:.3f} s wall\n",
      solver.steps, solver.rhs_evaluations, solver.jacobian_evaluations, solver.linear_setups,
      solver.error_test_failures, solver.nonlinear_failures, solver.restarts,
      solver.saturation_events, solver.wall_seconds);
  return s;
}

}  // namespace ermcsi
