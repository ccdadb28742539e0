#include "sim/closed_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ermcsi/sim/mrac.h"


namespace ermcsi {

namespace {

// MRAC's fixed gains come from the designer's robot (spec.robot: without the scenario's payload,
// which is a change of the plant the a-priori model does not know) and the design's Ā, B̄.
Expected<std::shared_ptr<const Controller>> mrac_controller(const ClosedLoopSpec& spec,
                                                            const std::vector<double>& theta0) {
  auto nominal = mrac_nominal_gains(spec.robot, spec.design.model, spec.controller.mrac, theta0);
  if (!nominal) return nominal.error();
  return make_mrac_controller(spec.controller, spec.design.C_E, *nominal);
}

}  // namespace

Expected<ClosedLoopModel> ClosedLoopModel::build(const ClosedLoopSpec& spec,
                                                 const SimulatorOptions& options) {
  const Scenario& sc = spec.scenario;
  ClosedLoopModel md;
  md.robot = spec.robot;
  if (sc.payload) {
    auto carried = spec.robot.with_payload(*sc.payload);
    if (!carried) return carried.error();
    md.robot = *carried;
  }
  md.m = spec.robot.dof();
  md.mn = 2 * md.m;
  md.Abar = spec.design.model.Abar;
  md.Bbar = spec.design.model.Bbar;
  md.CE = spec.design.C_E;
  md.limits = spec.torque_limits();
  for (const JointInfo& j : spec.robot.joints()) {
    md.lower.push_back(j.lower);
    md.upper.push_back(j.upper);
  }
  const std::vector<double> zeros(static_cast<size_t>(md.m), 0.0);
  md.theta0 = sc.initial_theta.empty() ? zeros : sc.initial_theta;
  md.dtheta0 = sc.initial_dtheta.empty() ? zeros : sc.initial_dtheta;
  auto ctrl = spec.controller.kind == ControllerKind::kMrac
                  ? mrac_controller(spec, md.theta0)
                  : make_controller(spec.controller, md.CE, md.limits);
  if (!ctrl) return ctrl.error();
  md.controller = *ctrl;
  md.reference = sc.reference;
  auto noise = NoiseSequence::create(sc.noise, md.m, sc.duration);
  if (!noise) return noise.error();
  md.noise = *noise;
  md.theta_bar0 = md.theta0;
  md.layout = StateLayout(md.m, spec.design.model.order, md.controller->state_blocks(),
                          md.controller->num_states());
  md.ny = md.layout.size();
  md.duration = sc.duration;
  md.sample_period = options.sample_rate > 0.0 ? 1.0 / options.sample_rate : 0.0;
  return md;
}

void ClosedLoopModel::initial_state(double* y) const {
  std::fill(y, y + ny, 0.0);
  // The reference model starts at the scenario's posture (θ̄(0) = q0), so a start away from
  // zero is no initial error step.
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    y[layout.theta(i)] = theta0[I];
    y[layout.dtheta(i)] = y[layout.reference_state(i, 1)] = dtheta0[I];
    y[layout.reference_state(i, 0)] = theta_bar0[I];
  }
}

std::vector<double> ClosedLoopModel::absolute_tolerances(const SimulatorOptions& o) const {
  std::vector<double> a(static_cast<size_t>(ny));
  for (int i = 0; i < m; ++i) {
    a[static_cast<size_t>(layout.theta(i))] = o.atol_angle;
    a[static_cast<size_t>(layout.dtheta(i))] = o.atol_velocity;
    for (int k = 0; k < layout.order(); ++k)
      a[static_cast<size_t>(layout.reference_state(i, k))] = k == 0 ? o.atol_angle : o.atol_velocity;
  }
  for (const StateBlock& b : layout.controller_blocks())
    for (int k = 0; k < b.size; ++k)
      a[static_cast<size_t>(layout.controller_state(b.offset + k))] =
          b.gain ? o.atol_gain : o.atol_error_state;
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

ClosedLoopRun::ClosedLoopRun(const ClosedLoopModel& m) : model(&m), dyn_(m.robot.dynamics()) {
  const size_t M = static_cast<size_t>(m.m), MN = static_cast<size_t>(m.mn);
  r_seg_.assign(M, 0.0);
  piecewise_.assign(M, true);
  for (size_t i = 0; i < M; ++i) piecewise_[i] = m.reference.joints[i].piecewise_constant();
  held_x_.assign(MN, 0.0);
  held_u_.assign(M, 0.0);
  xm_.assign(MN, 0.0);
  for (std::vector<double>* v : {&r_, &u_, &ua_, &acc_, &acc2_, &q_, &v_, &sat_}) v->assign(M, 0.0);
  M_.resize(m.m, m.m);
  branch_.assign(M, 0);
  u_root_.assign(M, 0.0);
  for (int i = 0; i < m.m; ++i)
    if (std::isfinite(m.limits[static_cast<size_t>(i)])) root_joint_.push_back(i);
}

void ClosedLoopRun::lock_saturation(bool on) {
  locked_ = on;
  std::fill(branch_.begin(), branch_.end(), 0);
}

void ClosedLoopRun::sync_saturation(double t, const double* y) {
  if (!locked_) return;
  command(t, y, u_root_.data());
  for (size_t i = 0; i < branch_.size(); ++i) {
    const double u = u_root_[i], lim = model->limits[i];
    branch_[i] = u > lim ? 1 : u < -lim ? -1 : 0;
  }
}

void ClosedLoopRun::saturation_roots(double t, const double* y, double* g) {
  command(t, y, u_root_.data());
  for (size_t k = 0; k < root_joint_.size(); ++k) {
    const size_t i = static_cast<size_t>(root_joint_[k]);
    g[2 * k] = u_root_[i] - model->limits[i];
    g[2 * k + 1] = u_root_[i] + model->limits[i];
  }
}

int ClosedLoopRun::apply_saturation_roots(const int* roots_found) {
  int moved = 0;
  for (size_t k = 0; k < root_joint_.size(); ++k) {
    int& b = branch_[static_cast<size_t>(root_joint_[k])];
    const int before = b;
    if (roots_found[2 * k] > 0) b = 1;
    if (roots_found[2 * k] < 0 && b == 1) b = 0;
    if (roots_found[2 * k + 1] < 0) b = -1;
    if (roots_found[2 * k + 1] > 0 && b == -1) b = 0;
    moved += b != before ? 1 : 0;
  }
  return moved;
}

void ClosedLoopRun::resync_saturation(double t, const double* y) {
  // Under the relay-like saturation of the paper's gains (|u_cmd| up to 1e8 N m), u can sweep
  // the band [−u_L, u_L] within CVODE's root tolerance: the root of one surface is reported
  // while u already lies beyond the other. CVODE would never report that second crossing (its
  // root function starts on the far side), so the branch is set from u here.
  command(t, y, u_root_.data());
  for (int j : root_joint_) {
    const size_t i = static_cast<size_t>(j);
    const double u = u_root_[i], lim = model->limits[i];
    if (u > lim && branch_[i] != 1) branch_[i] = 1;
    else if (u < -lim && branch_[i] != -1) branch_[i] = -1;
  }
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
      reference(a, r_.data());
      const StateLayout& L = model->layout;
      ControllerSignals s{held_x_.data(), y + L.reference_offset(), r_.data()};
      model->controller->evaluate(s, y + L.controller_offset(), held_u_.data(), nullptr);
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
  const StateLayout& L = model->layout;
  for (int i = 0; i < model->m; ++i) {
    xm[L.theta(i)] = y[L.theta(i)] + model->noise.position(i, noise_k_);
    xm[L.dtheta(i)] = y[L.dtheta(i)] + model->noise.velocity(i, noise_k_);
  }
}

void ClosedLoopRun::command(double t, const double* y, double* u) {
  if (holding_) {
    std::copy(held_u_.begin(), held_u_.end(), u);
    return;
  }
  const StateLayout& L = model->layout;
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + L.reference_offset(), r_.data()};
  model->controller->evaluate(s, y + L.controller_offset(), u, nullptr);
}

void ClosedLoopRun::rhs(double t, const double* y, double* ydot) {
  const StateLayout& L = model->layout;
  const int m = model->m, nr = L.reference_size();
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + L.reference_offset(), r_.data()};
  model->controller->evaluate(s, y + L.controller_offset(), u_.data(),
                              ydot + L.controller_offset());
  const double* u = holding_ ? held_u_.data() : u_.data();
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    ua_[I] = applied(I, u[i]);
    q_[I] = y[L.theta(i)];
    v_[I] = y[L.dtheta(i)];
  }
  dyn_->acceleration(q_.data(), v_.data(), ua_.data(), acc_.data());
  for (int i = 0; i < m; ++i) {
    ydot[L.theta(i)] = v_[static_cast<size_t>(i)];
    ydot[L.dtheta(i)] = acc_[static_cast<size_t>(i)];
  }
  // Reference model, eq. (6).
  const double* xb = y + L.reference_offset();
  double* dxb = ydot + L.reference_offset();
  for (int k = 0; k < nr; ++k) {
    double d = 0.0;
    for (int j = 0; j < nr; ++j) d += model->Abar(k, j) * xb[j];
    for (int j = 0; j < m; ++j) d += model->Bbar(k, j) * r_[static_cast<size_t>(j)];
    dxb[k] = d;
  }
}

// The plant rows: ∂θ̈/∂(θ, θ̇) at fixed torque by central differences of the robot's forward
// dynamics (2m evaluations; smooth, O(1) entries), plus ∂θ̈/∂u = M⁻¹ diag(sat') chained with
// the controller's analytic derivatives. KDL gives no analytic derivatives, and the Jacobian is
// evaluated on a few percent of the steps, so differences cost little.
void ClosedLoopRun::plant_jacobian(Eigen::Map<Eigen::MatrixXd>& J) {
  const StateLayout& L = model->layout;
  const int m = model->m;
  for (int i = 0; i < m; ++i) J(L.theta(i), L.dtheta(i)) = 1.0;
  for (int j = 0; j < 2 * m; ++j) {
    const int col = j % 2 == 0 ? L.theta(j / 2) : L.dtheta(j / 2);
    double* var = (j % 2 == 0) ? &q_[static_cast<size_t>(j / 2)] : &v_[static_cast<size_t>(j / 2)];
    const double x0 = *var, h = 1e-6 * std::max(1.0, std::abs(x0));
    *var = x0 + h;
    dyn_->acceleration(q_.data(), v_.data(), ua_.data(), acc_.data());
    *var = x0 - h;
    dyn_->acceleration(q_.data(), v_.data(), ua_.data(), acc2_.data());
    *var = x0;
    for (int i = 0; i < m; ++i)
      J(L.dtheta(i), col) =
          (acc_[static_cast<size_t>(i)] - acc2_[static_cast<size_t>(i)]) / (2.0 * h);
  }
  dyn_->mass_matrix(q_.data(), M_.data());
  // Into members, so that the products reuse their storage (the same products, the same values).
  G_ = M_.inverse();  // then M⁻¹ diag(sat'); as the paper runs always did
  for (int i = 0; i < m; ++i) G_.col(i) *= sat_[static_cast<size_t>(i)];
  Gx_.noalias() = G_ * cj_.du_dxmeas;
  Gb_.noalias() = G_ * cj_.du_dxbar;
  Gc_.noalias() = G_ * cj_.du_dc;
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < model->mn; ++k) {
      J(L.dtheta(i), k) += Gx_(i, k);
      J(L.dtheta(i), L.reference_offset() + k) += Gb_(i, k);
    }
    for (int k = 0; k < L.controller_size(); ++k)
      J(L.dtheta(i), L.controller_state(k)) += Gc_(i, k);
  }
}

// The plant rows are accumulated into, so they start at zero; of the other rows only what
// jacobian() does not assign is zeroed: at 6 joints the controller's ∂ċ/∂c block is 85 % of J.
void ClosedLoopRun::zero_unassigned(Eigen::Map<Eigen::MatrixXd>& J) const {
  const StateLayout& L = model->layout;
  const int ro = L.reference_offset(), co = L.controller_offset(), ny = model->ny;
  J.topRows(ro).setZero();
  J.block(ro, 0, co - ro, ro).setZero();
  J.block(ro, co, co - ro, ny - co).setZero();
  if (holding_) J.block(co, 0, ny - co, model->mn).setZero();
}

void ClosedLoopRun::jacobian(double t, const double* y, Eigen::Map<Eigen::MatrixXd> J) {
  const StateLayout& L = model->layout;
  const int m = model->m, nr = L.reference_size(), nc = L.controller_size();
  zero_unassigned(J);
  measure(y, xm_.data());
  reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + L.reference_offset(), r_.data()};
  const double* c = y + L.controller_offset();
  model->controller->evaluate(s, c, u_.data(), nullptr);
  model->controller->jacobian(s, c, &cj_);
  const double* u = holding_ ? held_u_.data() : u_.data();
  for (int i = 0; i < m; ++i) {
    const size_t I = static_cast<size_t>(i);
    ua_[I] = applied(I, u[i]);
    const bool linear = locked_ ? branch_[I] == 0 : std::abs(u[i]) < model->limits[I];
    sat_[I] = (!holding_ && linear) ? 1.0 : 0.0;
    q_[I] = y[L.theta(i)];
    v_[I] = y[L.dtheta(i)];
  }
  plant_jacobian(J);
  const int ro = L.reference_offset(), co = L.controller_offset();
  J.block(ro, ro, nr, nr) = model->Abar;
  J.block(co, ro, nc, nr) = cj_.dc_dxbar;
  J.block(co, co, nc, nc) = cj_.dc_dc;
  if (!holding_) J.block(co, 0, nc, model->mn) = cj_.dc_dxmeas;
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
  m_.saturated_time.assign(M, 0.0);
  m_.torque_variation_rate.assign(M, 0.0);
  m_.switching_rate.assign(M, 0.0);
  m_.control_effort.assign(M, 0.0);
  m_.max_abs_error.assign(M, 0.0);
  m_.position_limit_time.assign(M, 0.0);
  m_.max_position_limit_excess.assign(M, 0.0);
  sat_time_.assign(M, 0.0);
  outside_time_.assign(M, 0.0);
  for (size_t i = 0; i < M; ++i) chatter_.emplace_back(model.limits[i]);
  u_.assign(M, 0.0);
  r_.assign(M, 0.0);
  xm_.assign(static_cast<size_t>(model.mn), 0.0);
  for (Point* p : {&left_, &right_})
    for (std::vector<double>* v :
         {&p->abs_e, &p->dabs_e, &p->e2, &p->de2, &p->effort, &p->saturated, &p->outside})
      v->assign(M, 0.0);
  m_.has_gains = model.layout.core_size() < model.layout.size();
}

void MetricsAccumulator::evaluate(ClosedLoopRun& run, double t, const double* y, Point* p) {
  const StateLayout& L = model_.layout;
  run.command(t, y, u_.data());
  p->t = t;
  for (int i = 0; i < model_.m; ++i) {
    const size_t I = static_cast<size_t>(i);
    const double e = y[L.reference_state(i, 0)] - y[L.theta(i)];
    const double de = y[L.reference_state(i, 1)] - y[L.dtheta(i)];
    const double lim = model_.limits[I];
    const double ua = std::clamp(u_[I], -lim, lim);
    p->abs_e[I] = std::abs(e);
    p->dabs_e[I] = e > 0.0 ? de : e < 0.0 ? -de : 0.0;
    p->e2[I] = e * e;
    p->de2[I] = 2.0 * e * de;
    p->effort[I] = ua * ua;
    p->saturated[I] = std::abs(u_[I]) >= lim ? 1.0 : 0.0;
    p->outside[I] = position_excess(i, y) > 0.0 ? 1.0 : 0.0;
  }
}

double MetricsAccumulator::position_excess(int i, const double* y) const {
  const size_t I = static_cast<size_t>(i);
  const double q = y[model_.layout.theta(i)];
  return std::max({0.0, model_.lower[I] - q, q - model_.upper[I]});
}

void MetricsAccumulator::peaks(const Point& p, const double* y) {
  for (int i = 0; i < model_.m; ++i) {
    const size_t I = static_cast<size_t>(i);
    const double lim = model_.limits[I];
    m_.peak_commanded_torque[I] = std::max(m_.peak_commanded_torque[I], std::abs(u_[I]));
    m_.peak_applied_torque[I] =
        std::max(m_.peak_applied_torque[I], std::min(std::abs(u_[I]), lim));
    m_.max_abs_error[I] = std::max(m_.max_abs_error[I], p.abs_e[I]);
    m_.max_position_limit_excess[I] =
        std::max(m_.max_position_limit_excess[I], position_excess(i, y));
  }
  if (model_.reference.value(0, p.t) <= 0.0)
    m_.max_sink_theta1 = std::max(m_.max_sink_theta1, -y[model_.layout.theta(0)]);
}

void MetricsAccumulator::begin_segment(ClosedLoopRun& run, double t, const double* y) {
  evaluate(run, t, y, &left_);
  peaks(left_, y);
  for (size_t I = 0; I < chatter_.size(); ++I) chatter_[I].begin(t, u_[I]);
}

void MetricsAccumulator::step(ClosedLoopRun& run, double t, const double* y) {
  evaluate(run, t, y, &right_);
  peaks(right_, y);
  for (size_t I = 0; I < chatter_.size(); ++I) chatter_[I].step(t, u_[I]);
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
    outside_time_[I] += 0.5 * h * (a.outside[I] + b.outside[I]);
  }
  std::swap(left_, right_);
}

void MetricsAccumulator::reserve(long samples) {
  if (!traj_ || samples <= 0) return;
  // Capped: a long run that diverges early should not hold memory for all of its grid (beyond
  // the cap the vectors grow as usual).
  const size_t n = static_cast<size_t>(std::min(samples, 1L << 20));
  traj_->t.reserve(n);
  for (std::vector<Eigen::VectorXd>* v : {&traj_->r, &traj_->theta_bar, &traj_->theta,
                                          &traj_->dtheta, &traj_->u_cmd, &traj_->u})
    v->reserve(n);
  if (m_.has_gains)
    for (std::vector<Eigen::VectorXd>* v : {&traj_->kp, &traj_->kf, &traj_->kf_dynamic})
      v->reserve(n);
}

void MetricsAccumulator::sample(ClosedLoopRun& run, double t, const double* y) {
  const StateLayout& L = model_.layout;
  run.measure(y, xm_.data());
  run.reference(t, r_.data());
  ControllerSignals s{xm_.data(), y + L.reference_offset(), r_.data()};
  // Into a member: the gain matrices keep their storage from sample to sample.
  std::vector<GainMatrix>& g = gains_;
  model_.controller->gains_into(s, y + L.controller_offset(), &g);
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
  if (traj_) record(run, t, y);
}

void MetricsAccumulator::record(ClosedLoopRun& run, double t, const double* y) {
  const StateLayout& L = model_.layout;
  const int m = model_.m;
  run.command(t, y, u_.data());
  traj_->t.push_back(t);
  // Each sample is one vector per signal (Trajectory's layout), built in place.
  const auto per_joint = [&](std::vector<Eigen::VectorXd>& series, const auto& value) {
    Eigen::VectorXd& v = series.emplace_back(m);
    for (int i = 0; i < m; ++i) v(i) = value(i, static_cast<size_t>(i));
  };
  per_joint(traj_->r, [&](int i, size_t) { return model_.reference.value(i, t); });
  per_joint(traj_->theta_bar, [&](int i, size_t) { return y[L.reference_state(i, 0)]; });
  per_joint(traj_->theta, [&](int i, size_t) { return y[L.theta(i)]; });
  per_joint(traj_->dtheta, [&](int i, size_t) { return y[L.dtheta(i)]; });
  per_joint(traj_->u_cmd, [&](int, size_t I) { return u_[I]; });
  per_joint(traj_->u, [&](int, size_t I) {
    return std::clamp(u_[I], -model_.limits[I], model_.limits[I]);
  });
  const std::vector<GainMatrix>& g = gains_;
  if (g.size() >= 2) {
    const auto flat = [](std::vector<Eigen::VectorXd>& series, const Eigen::MatrixXd& M) {
      Eigen::VectorXd& v = series.emplace_back(M.size());
      for (Eigen::Index i = 0, k = 0; i < M.rows(); ++i)
        for (Eigen::Index j = 0; j < M.cols(); ++j) v(k++) = M(i, j);
    };
    flat(traj_->kp, g[0].full);
    flat(traj_->kf, g[1].full);
    flat(traj_->kf_dynamic, g[1].dynamic);
    traj_->kp_rows = static_cast<int>(g[0].full.rows());
    traj_->kp_cols = static_cast<int>(g[0].full.cols());
    traj_->kf_rows = static_cast<int>(g[1].full.rows());
    traj_->kf_cols = static_cast<int>(g[1].full.cols());
  }
}

Metrics MetricsAccumulator::finish(ClosedLoopRun& run, const double* y) {
  const StateLayout& L = model_.layout;
  run.measure(y, xm_.data());
  run.reference(model_.duration, r_.data());
  ControllerSignals s{xm_.data(), y + L.reference_offset(), r_.data()};
  std::vector<GainMatrix>& g = gains_;
  model_.controller->gains_into(s, y + L.controller_offset(), &g);
  if (g.size() >= 2) {
    m_.kp_norm_final = g[0].full.norm();
    m_.kf_norm_final = g[1].full.norm();
    m_.kf_integrator_norm_final = g[1].dynamic.norm();
  }
  m_.kf_norm_slope_last_third = least_squares_slope(slope_t_, slope_y_);
  for (size_t i = 0; i < sat_time_.size(); ++i) {
    m_.saturated_fraction[i] = sat_time_[i] / model_.duration;
    m_.saturated_time[i] = sat_time_[i];
    m_.torque_variation_rate[i] = chatter_[i].variation_rate(model_.duration);
    m_.switching_rate[i] = chatter_[i].switching_rate();
    m_.position_limit_time[i] = outside_time_[i];
  }
  return m_;
}

}  // namespace ermcsi
