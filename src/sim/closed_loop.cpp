#include "sim/closed_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/design/compensator.h"

namespace ermcsi {

Expected<ClosedLoopModel> ClosedLoopModel::build(const Scenario& scenario,
                                                 const ControllerSpec& spec,
                                                 const SimulatorOptions& options) {
  ClosedLoopModel md;
  auto arm = PlanarArm::create(scenario.arm);
  if (!arm) return arm.error();
  md.arm = *arm;
  md.m = scenario.dof();
  md.mn = 2 * md.m;
  auto design = synthesize(DesignOptions::paper(md.m, scenario.settling_time, scenario.zeta,
                                                spec.kind == ControllerKind::kPid ? 1.0 : spec.d));
  if (!design) return design.error();
  md.Abar = design->model.Abar;
  md.Bbar = design->model.Bbar;
  md.CE = design->C_E;
  auto ctrl = make_controller(spec, md.CE, scenario.torque_limits);
  if (!ctrl) return ctrl.error();
  md.controller = *ctrl;
  md.reference = scenario.reference;
  auto noise = NoiseSequence::create(scenario.noise, md.m, scenario.duration);
  if (!noise) return noise.error();
  md.noise = *noise;
  md.limits = scenario.torque_limits;
  md.theta0 = scenario.initial_theta.empty() ? std::vector<double>(static_cast<size_t>(md.m), 0.0)
                                             : scenario.initial_theta;
  md.dtheta0 = scenario.initial_dtheta.empty()
                   ? std::vector<double>(static_cast<size_t>(md.m), 0.0)
                   : scenario.initial_dtheta;
  md.blocks = md.controller->state_blocks();
  md.nc = md.controller->num_states();
  md.ny = 2 * md.mn + md.nc;
  md.core_size = md.ny;
  for (const StateBlock& b : md.blocks)
    if (b.gain) md.core_size = std::min(md.core_size, 2 * md.mn + b.offset);
  md.duration = scenario.duration;
  md.sample_period = options.sample_rate > 0.0 ? 1.0 / options.sample_rate : 0.0;
  return md;
}

void ClosedLoopModel::initial_state(double* y) const {
  std::fill(y, y + ny, 0.0);
  for (int i = 0; i < m; ++i) {
    y[2 * i] = theta0[static_cast<size_t>(i)];
    y[2 * i + 1] = dtheta0[static_cast<size_t>(i)];
  }
}

std::vector<double> ClosedLoopModel::absolute_tolerances(const SimulatorOptions& o) const {
  std::vector<double> a(static_cast<size_t>(ny));
  for (int i = 0; i < mn; ++i) {
    a[static_cast<size_t>(i)] = i % 2 == 0 ? o.atol_angle : o.atol_velocity;
    a[static_cast<size_t>(mn + i)] = i % 2 == 0 ? o.atol_angle : o.atol_velocity;
  }
  for (const StateBlock& b : blocks)
    for (int k = 0; k < b.size; ++k)
      a[static_cast<size_t>(2 * mn + b.offset + k)] = b.gain ? o.atol_gain : o.atol_error_state;
  return a;
}

std::vector<double> ClosedLoopModel::breakpoints(double sample_rate) const {
  std::vector<double> b = reference.breakpoints(0.0, duration);
  const std::vector<double> nb = noise.breakpoints(0.0, duration);
  b.insert(b.end(), nb.begin(), nb.end());
  if (sample_rate > 0.0) {
    const long n = std::lround(sample_rate * duration);
    for (long k = 1; k < n; ++k) b.push_back(static_cast<double>(k) / sample_rate);
  }
  std::sort(b.begin(), b.end());
  // Merge points closer than 1e-12 s (e.g. a reference edge on a noise hold boundary).
  std::vector<double> out;
  for (double t : b)
    if (out.empty() || t - out.back() > 1e-12 * std::max(1.0, t)) out.push_back(t);
  return out;
}

ClosedLoopRun::ClosedLoopRun(const ClosedLoopModel& m) : model(&m) {
  const size_t M = static_cast<size_t>(m.m), MN = static_cast<size_t>(m.mn);
  r_seg_.assign(M, 0.0);
  piecewise_.assign(M, true);
  for (size_t i = 0; i < M; ++i) piecewise_[i] = m.reference.joints[i].kind != SignalKind::kSine;
  held_x_.assign(MN, 0.0);
  held_u_.assign(M, 0.0);
  xm_.assign(MN, 0.0);
  r_.assign(M, 0.0);
  u_.assign(M, 0.0);
  ua_.assign(M, 0.0);
  acc_.assign(M, 0.0);
  acc2_.assign(M, 0.0);
  xp_.assign(MN, 0.0);
}

void ClosedLoopRun::begin_segment(double a, double b, const double* y) {
  const double mid = 0.5 * (a + b);
  noise_k_ = model->noise.interval(mid);
  for (int i = 0; i < model->m; ++i) r_seg_[static_cast<size_t>(i)] = model->reference.value(i, mid);
  if (model->sample_period > 0.0) {
    const double k = a / model->sample_period;
    if (std::abs(k - std::round(k)) < 1e-6) {
      holding_ = false;
      measure(y, held_x_.data());
      double r[64];
      reference(a, r);
      ControllerSignals s{held_x_.data(), y + model->mn, r};
      model->controller->evaluate(s, y + 2 * model->mn, held_u_.data(), nullptr);
      holding_ = true;
    }
  }
}

void ClosedLoopRun::reference(double t, double* r) const {
  for (int i = 0; i < model->m; ++i)
    r[i] = piecewise_[static_cast<size_t>(i)] ? r_seg_[static_cast<size_t>(i)]
                                              : model->reference.value(i, t);
}

void ClosedLoopRun::measure(const double* y, double* xm) const {
  if (holding_) {
    std::copy(held_x_.begin(), held_x_.end(), xm);
    return;
  }
  for (int i = 0; i < model->m; ++i) {
    xm[2 * i] = y[2 * i] + model->noise.position(i, noise_k_);
    xm[2 * i + 1] = y[2 * i + 1] + model->noise.velocity(i, noise_k_);
  }
}

void ClosedLoopRun::command(double t, const double* y, double* u) {
  if (holding_) {
    std::copy(held_u_.begin(), held_u_.end(), u);
    return;
  }
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + model->mn, r_.data()};
  model->controller->evaluate(s, y + 2 * model->mn, u, nullptr);
}

void ClosedLoopRun::rhs(double t, const double* y, double* ydot) {
  const int m = model->m, mn = model->mn;
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + mn, r_.data()};
  model->controller->evaluate(s, y + 2 * mn, u_.data(), ydot + 2 * mn);
  const double* u = holding_ ? held_u_.data() : u_.data();
  double q[32], v[32];
  for (int i = 0; i < m; ++i) {
    const double L = model->limits[static_cast<size_t>(i)];
    ua_[static_cast<size_t>(i)] = std::clamp(u[i], -L, L);
    q[i] = y[2 * i];
    v[i] = y[2 * i + 1];
  }
  model->arm.acceleration(q, v, ua_.data(), acc_.data());
  for (int i = 0; i < m; ++i) {
    ydot[2 * i] = v[i];
    ydot[2 * i + 1] = acc_[static_cast<size_t>(i)];
  }
  // Reference model, eq. (6): decoupled blocks, so only the nonzero pattern of Ā, B̄ matters.
  for (int k = 0; k < mn; ++k) {
    double d = 0.0;
    for (int j = 0; j < mn; ++j) d += model->Abar(k, j) * y[mn + j];
    for (int j = 0; j < m; ++j) d += model->Bbar(k, j) * r_[static_cast<size_t>(j)];
    ydot[mn + k] = d;
  }
}

void ClosedLoopRun::jacobian(double t, const double* y, Eigen::Map<Eigen::MatrixXd> J) {
  const int m = model->m, mn = model->mn, nc = model->nc;
  J.setZero();
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + mn, r_.data()};
  const double* c = y + 2 * mn;
  model->controller->evaluate(s, c, u_.data(), nullptr);
  model->controller->jacobian(s, c, &cj_);
  const double* u = holding_ ? held_u_.data() : u_.data();
  double q[32], v[32], ua[32], sat[32];
  for (int i = 0; i < m; ++i) {
    const double L = model->limits[static_cast<size_t>(i)];
    ua[i] = std::clamp(u[i], -L, L);
    sat[i] = (!holding_ && std::abs(u[i]) < L) ? 1.0 : 0.0;
    q[i] = y[2 * i];
    v[i] = y[2 * i + 1];
  }
  // Plant: ∂θ̈/∂(θ, θ̇) at fixed torque by central differences (smooth, O(1) entries), and
  // ∂θ̈/∂u = M⁻¹ diag(sat') chained with the controller's analytic derivatives.
  for (int i = 0; i < m; ++i) J(2 * i, 2 * i + 1) = 1.0;
  for (int k = 0; k < mn; ++k) {
    double* var = (k % 2 == 0) ? &q[k / 2] : &v[k / 2];
    const double x0 = *var, h = 1e-6 * std::max(1.0, std::abs(x0));
    *var = x0 + h;
    model->arm.acceleration(q, v, ua, acc_.data());
    *var = x0 - h;
    model->arm.acceleration(q, v, ua, acc2_.data());
    *var = x0;
    for (int i = 0; i < m; ++i)
      J(2 * i + 1, k) =
          (acc_[static_cast<size_t>(i)] - acc2_[static_cast<size_t>(i)]) / (2.0 * h);
  }
  const Eigen::MatrixXd Minv =
      model->arm.mass_matrix(Eigen::Map<const Eigen::VectorXd>(q, m)).inverse();
  Eigen::MatrixXd G = Minv;  // M⁻¹ diag(sat')
  for (int i = 0; i < m; ++i) G.col(i) *= sat[i];
  Eigen::MatrixXd Gx = G * cj_.du_dxmeas, Gb = G * cj_.du_dxbar, Gc = G * cj_.du_dc;
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < mn; ++k) {
      J(2 * i + 1, k) += Gx(i, k);
      J(2 * i + 1, mn + k) += Gb(i, k);
    }
    for (int k = 0; k < nc; ++k) J(2 * i + 1, 2 * mn + k) += Gc(i, k);
  }
  J.block(mn, mn, mn, mn) = model->Abar;
  J.block(2 * mn, mn, nc, mn) = cj_.dc_dxbar;
  J.block(2 * mn, 2 * mn, nc, nc) = cj_.dc_dc;
  if (!holding_) J.block(2 * mn, 0, nc, mn) = cj_.dc_dxmeas;
}

MetricsAccumulator::MetricsAccumulator(const ClosedLoopModel& model, Trajectory* trajectory)
    : model_(model), traj_(trajectory) {
  const size_t M = static_cast<size_t>(model.m);
  m_.iae.assign(M, 0.0);
  m_.ise.assign(M, 0.0);
  m_.itae.assign(M, 0.0);
  m_.peak_commanded_torque.assign(M, 0.0);
  m_.peak_applied_torque.assign(M, 0.0);
  m_.saturated_fraction.assign(M, 0.0);
  m_.control_effort.assign(M, 0.0);
  m_.max_abs_error.assign(M, 0.0);
  sat_time_.assign(M, 0.0);
  u_.assign(M, 0.0);
  r_.assign(M, 0.0);
  xm_.assign(static_cast<size_t>(model.mn), 0.0);
  for (Point* p : {&left_, &right_})
    for (std::vector<double>* v : {&p->abs_e, &p->dabs_e, &p->e2, &p->de2, &p->effort, &p->saturated})
      v->assign(M, 0.0);
  m_.has_gains = model.controller->name() != "pid";
}

void MetricsAccumulator::evaluate(ClosedLoopRun& run, double t, const double* y, Point* p) {
  const int m = model_.m, mn = model_.mn;
  run.command(t, y, u_.data());
  p->t = t;
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    const double e = y[mn + 2 * i] - y[2 * i];
    const double de = y[mn + 2 * i + 1] - y[2 * i + 1];
    const double L = model_.limits[I];
    const double ua = std::clamp(u_[I], -L, L);
    p->abs_e[I] = std::abs(e);
    p->dabs_e[I] = e > 0.0 ? de : e < 0.0 ? -de : 0.0;
    p->e2[I] = e * e;
    p->de2[I] = 2.0 * e * de;
    p->effort[I] = ua * ua;
    p->saturated[I] = std::abs(u_[I]) >= L ? 1.0 : 0.0;
  }
}

void MetricsAccumulator::peaks(const Point& p, const double* y) {
  const int m = model_.m;
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    const double L = model_.limits[I];
    m_.peak_commanded_torque[I] = std::max(m_.peak_commanded_torque[I], std::abs(u_[I]));
    m_.peak_applied_torque[I] =
        std::max(m_.peak_applied_torque[I], std::min(std::abs(u_[I]), L));
    m_.max_abs_error[I] = std::max(m_.max_abs_error[I], p.abs_e[I]);
  }
  if (model_.reference.value(0, p.t) <= 0.0)
    m_.max_sink_theta1 = std::max(m_.max_sink_theta1, -y[0]);
}

void MetricsAccumulator::begin_segment(ClosedLoopRun& run, double t, const double* y) {
  evaluate(run, t, y, &left_);
  peaks(left_, y);
}

void MetricsAccumulator::step(ClosedLoopRun& run, double t, const double* y) {
  evaluate(run, t, y, &right_);
  peaks(right_, y);
  const Point& a = left_;
  const Point& b = right_;
  const double h = b.t - a.t, h2 = h * h / 12.0;
  for (size_t I = 0; I < m_.iae.size(); ++I) {
    m_.iae[I] += 0.5 * h * (a.abs_e[I] + b.abs_e[I]) + h2 * (a.dabs_e[I] - b.dabs_e[I]);
    m_.ise[I] += 0.5 * h * (a.e2[I] + b.e2[I]) + h2 * (a.de2[I] - b.de2[I]);
    // f = t|e|, f' = |e| + t d|e|/dt
    const double fa = a.t * a.abs_e[I], fb = b.t * b.abs_e[I];
    const double dfa = a.abs_e[I] + a.t * a.dabs_e[I], dfb = b.abs_e[I] + b.t * b.dabs_e[I];
    m_.itae[I] += 0.5 * h * (fa + fb) + h2 * (dfa - dfb);
    m_.control_effort[I] += 0.5 * h * (a.effort[I] + b.effort[I]);
    sat_time_[I] += 0.5 * h * (a.saturated[I] + b.saturated[I]);
  }
  std::swap(left_, right_);
}

void MetricsAccumulator::sample(ClosedLoopRun& run, double t, const double* y) {
  const int m = model_.m, mn = model_.mn;
  run.measure(y, xm_.data());
  run.reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + mn, r_.data()};
  std::vector<GainMatrix> g = model_.controller->gains(s, y + 2 * mn);
  if (g.size() >= 2) {
    const double kp = g[0].full.norm(), kf = g[1].full.norm();
    m_.kp_norm_max = std::max(m_.kp_norm_max, kp);
    m_.kf_norm_max = std::max(m_.kf_norm_max, kf);
    m_.kf_integrator_norm_max = std::max(m_.kf_integrator_norm_max, g[1].dynamic.norm());
    if (t >= 2.0 * model_.duration / 3.0) {
      slope_t_.push_back(t);
      slope_y_.push_back(kf);
    }
  }
  if (!traj_) return;
  run.command(t, y, u_.data());
  traj_->t.push_back(t);
  Eigen::VectorXd r(m), tb(m), th(m), dth(m), uc(m), ua(m);
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    r(i) = model_.reference.value(i, t);
    tb(i) = y[mn + 2 * i];
    th(i) = y[2 * i];
    dth(i) = y[2 * i + 1];
    uc(i) = u_[I];
    ua(i) = std::clamp(u_[I], -model_.limits[I], model_.limits[I]);
  }
  traj_->r.push_back(r);
  traj_->theta_bar.push_back(tb);
  traj_->theta.push_back(th);
  traj_->dtheta.push_back(dth);
  traj_->u_cmd.push_back(uc);
  traj_->u.push_back(ua);
  if (g.size() >= 2) {
    const auto flat = [](const Eigen::MatrixXd& M) {
      Eigen::VectorXd v(M.size());
      for (Eigen::Index i = 0, k = 0; i < M.rows(); ++i)
        for (Eigen::Index j = 0; j < M.cols(); ++j) v(k++) = M(i, j);
      return v;
    };
    traj_->kp.push_back(flat(g[0].full));
    traj_->kf.push_back(flat(g[1].full));
    traj_->kf_dynamic.push_back(flat(g[1].dynamic));
    traj_->kp_rows = static_cast<int>(g[0].full.rows());
    traj_->kp_cols = static_cast<int>(g[0].full.cols());
    traj_->kf_rows = static_cast<int>(g[1].full.rows());
    traj_->kf_cols = static_cast<int>(g[1].full.cols());
  }
}

Metrics MetricsAccumulator::finish(ClosedLoopRun& run, const double* y) {
  const int mn = model_.mn;
  run.measure(y, xm_.data());
  run.reference(model_.duration, r_.data());
  ControllerSignals s{xm_.data(), y + mn, r_.data()};
  std::vector<GainMatrix> g = model_.controller->gains(s, y + 2 * mn);
  if (g.size() >= 2) {
    m_.kp_norm_final = g[0].full.norm();
    m_.kf_norm_final = g[1].full.norm();
    m_.kf_integrator_norm_final = g[1].dynamic.norm();
  }
  m_.kf_norm_slope_last_third = least_squares_slope(slope_t_, slope_y_);
  for (size_t i = 0; i < sat_time_.size(); ++i)
    m_.saturated_fraction[i] = sat_time_[i] / model_.duration;
  return m_;
}

}  // namespace ermcsi
