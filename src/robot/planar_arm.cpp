#include "ermcsi/robot/planar_arm.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <utility>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {
namespace {

Status check_list(const std::string& field, const std::vector<double>& v, size_t n,
                  bool strictly_positive) {
  if (v.size() != n)
    return invalid_input(fmt::format("{}: has {} entries, expected {} (one per link)", field,
                                     v.size(), n));
  for (size_t i = 0; i < n; ++i) {
    const std::string f = fmt::format("{}[{}]", field, i + 1);
    if (strictly_positive) {
      ERMCSI_RETURN_IF_ERROR(require_greater(f, v[i], 0.0));
    } else {
      ERMCSI_RETURN_IF_ERROR(require_in_range(f, v[i], 0.0, 1e300));
    }
  }
  return Status::Ok();
}

}  // namespace

Status ArmParameters::Validate() const {
  const size_t n = length.size();
  if (n < 1 || n > static_cast<size_t>(limits::kMaxLinks))
    return invalid_input(fmt::format("arm.length: {} links is outside the allowed range [1, {}]{}",
                                     n, limits::kMaxLinks,
                                     n < 1 ? "" : limits::raise_hint("kMaxLinks")));
  ERMCSI_RETURN_IF_ERROR(check_list("arm.length", length, n, true));
  ERMCSI_RETURN_IF_ERROR(check_list("arm.com", com, n, false));
  ERMCSI_RETURN_IF_ERROR(check_list("arm.mass", mass, n, true));
  ERMCSI_RETURN_IF_ERROR(check_list("arm.inertia", inertia, n, false));
  if (!viscous_friction.empty())
    ERMCSI_RETURN_IF_ERROR(check_list("arm.friction", viscous_friction, n, false));
  ERMCSI_RETURN_IF_ERROR(require_in_range("arm.payload", payload, 0.0, 1e300));
  ERMCSI_RETURN_IF_ERROR(require_in_range("arm.gravity", gravity, 0.0, 1e300));
  return Status::Ok();
}

Expected<PlanarArm> PlanarArm::create(const ArmParameters& params) {
  ERMCSI_RETURN_IF_ERROR(params.Validate());
  PlanarArm arm;
  arm.p_ = params;
  arm.n_ = params.dof();
  arm.closed_form_ = arm.n_ == 2 && !params.force_general_algorithm;
  return arm;
}

// General N: the recursive Newton–Euler algorithm (RNEA) for a planar chain, the standard
// inverse-dynamics recursion (Featherstone, "Rigid Body Dynamics Algorithms", ch. 5, reduced to
// the plane). Forward pass, base to tip: link k turns at ω_k = Σ_{j<=k} θ̇_j with α_k = Σ θ̈_j;
// its joint origin accelerates as a_{k+1} = a_k + α_k L_k⊥ − ω_k² L_k (L_k = l_k e(φ_k)), its
// centre of mass as a_ck = a_k + α_k c_k⊥ − ω_k² c_k (c_k = r_k e(φ_k)); gravity enters as an
// upward base acceleration g. Backward pass, tip to base: the force through joint k is
// f_k = m_k a_ck + f_{k+1} (f_{N+1} = payload · a_{N+1}) and its torque
// τ_k = J_k α_k + c_k × m_k a_ck + L_k × f_{k+1} + τ_{k+1}. Then g(θ) = ID(θ, 0, 0),
// C θ̇ = ID(θ, θ̇, 0) without gravity, and column i of M = ID(θ, 0, e_i) without gravity
// (N passes, O(N²)); tests/sim/test_arm.cpp checks all three against an independent Lagrangian.
namespace {

double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

}  // namespace

void PlanarRneaWork::set_configuration(const ArmParameters& p, const double* q) {
  const size_t n = p.length.size();
  c.resize(n);
  s.resize(n);
  acx.resize(n);
  acy.resize(n);
  alpha.resize(n);
  double phi = 0.0;
  for (size_t k = 0; k < n; ++k) {
    phi += q[k];
    c[k] = std::cos(phi);
    s[k] = std::sin(phi);
  }
}

void planar_rnea(const ArmParameters& p, PlanarRneaWork& w, const double* v, const double* a,
                 double g, double* tau) {
  const size_t n = p.length.size();
  double wz = 0.0, al = 0.0, ax = 0.0, ay = g;  // joint-origin acceleration
  for (size_t k = 0; k < n; ++k) {
    if (v) wz += v[k];
    if (a) al += a[k];
    w.alpha[k] = al;
    const double lx = p.length[k] * w.c[k], ly = p.length[k] * w.s[k];
    const double cx = p.com[k] * w.c[k], cy = p.com[k] * w.s[k];
    w.acx[k] = ax - al * cy - wz * wz * cx;
    w.acy[k] = ay + al * cx - wz * wz * cy;
    ax += -al * ly - wz * wz * lx;
    ay += al * lx - wz * wz * ly;
  }
  double fx = p.payload * ax, fy = p.payload * ay, t = 0.0;  // from beyond the last joint
  for (size_t k = n; k-- > 0;) {
    const double lx = p.length[k] * w.c[k], ly = p.length[k] * w.s[k];
    const double cx = p.com[k] * w.c[k], cy = p.com[k] * w.s[k];
    const double mx = p.mass[k] * w.acx[k], my = p.mass[k] * w.acy[k];
    t += p.inertia[k] * w.alpha[k] + cross(cx, cy, mx, my) + cross(lx, ly, fx, fy);
    fx += mx;
    fy += my;
    tau[k] = t;
  }
}

void planar_rnea_mass_matrix(const ArmParameters& p, PlanarRneaWork& w, double* M) {
  const int n = p.dof();
  w.e.assign(static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    w.e[static_cast<size_t>(i)] = 1.0;
    planar_rnea(p, w, nullptr, w.e.data(), 0.0, M + static_cast<size_t>(i) * static_cast<size_t>(n));
    w.e[static_cast<size_t>(i)] = 0.0;
  }
  Eigen::Map<Eigen::MatrixXd> m(M, n, n);
  m = 0.5 * (m + m.transpose()).eval();  // symmetric to rounding; make it exactly so for the LLT
}

namespace {

// τ = ID(q, v, a) with gravity g (pass 0 to drop it); v, a may be null (= 0).
Eigen::VectorXd rnea(const ArmParameters& p, const Eigen::VectorXd& q, const Eigen::VectorXd* v,
                     const Eigen::VectorXd* a, double g) {
  PlanarRneaWork w;
  w.set_configuration(p, q.data());
  Eigen::VectorXd tau(p.dof());
  planar_rnea(p, w, v ? v->data() : nullptr, a ? a->data() : nullptr, g, tau.data());
  return tau;
}

Eigen::MatrixXd rnea_mass_matrix(const ArmParameters& p, const Eigen::VectorXd& q) {
  PlanarRneaWork w;
  w.set_configuration(p, q.data());
  Eigen::MatrixXd M(p.dof(), p.dof());
  planar_rnea_mass_matrix(p, w, M.data());
  return M;
}

}  // namespace

Eigen::MatrixXd PlanarArm::mass_matrix(const Eigen::VectorXd& q) const {
  if (!closed_form_) return rnea_mass_matrix(p_, q);
  const double m1 = p_.mass[0], m2 = p_.mass[1], mp = p_.payload;
  const double l1 = p_.length[0], l2 = p_.length[1], r1 = p_.com[0], r2 = p_.com[1];
  const double i2 = p_.inertia[1] + m2 * r2 * r2 + mp * l2 * l2;  // link 2 + payload about joint 2
  const double k = l1 * (m2 * r2 + mp * l2) * std::cos(q(1));
  Eigen::MatrixXd M(2, 2);
  M(0, 0) = p_.inertia[0] + m1 * r1 * r1 + (m2 + mp) * l1 * l1 + i2 + 2.0 * k;
  M(0, 1) = M(1, 0) = i2 + k;
  M(1, 1) = i2;
  return M;
}

Eigen::VectorXd PlanarArm::coriolis(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  if (!closed_form_) return rnea(p_, q, &v, nullptr, 0.0);
  const double h = p_.length[0] * (p_.mass[1] * p_.com[1] + p_.payload * p_.length[1]) *
                   std::sin(q(1));
  Eigen::VectorXd c(2);
  c(0) = -h * (2.0 * v(0) * v(1) + v(1) * v(1));
  c(1) = h * v(0) * v(0);
  return c;
}

Eigen::VectorXd PlanarArm::gravity(const Eigen::VectorXd& q) const {
  if (!closed_form_) return rnea(p_, q, nullptr, nullptr, p_.gravity);
  const double m1 = p_.mass[0], m2 = p_.mass[1], mp = p_.payload;
  const double c1 = std::cos(q(0)), c12 = std::cos(q(0) + q(1));
  const double a2 = (m2 * p_.com[1] + mp * p_.length[1]) * c12;
  Eigen::VectorXd g(2);
  g(0) = p_.gravity * ((m1 * p_.com[0] + (m2 + mp) * p_.length[0]) * c1 + a2);
  g(1) = p_.gravity * a2;
  return g;
}

Eigen::VectorXd PlanarArm::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                        const Eigen::VectorXd& torque) const {
  Eigen::VectorXd rhs = torque - coriolis(q, v) - gravity(q);
  if (!p_.viscous_friction.empty())
    for (int i = 0; i < n_; ++i) rhs(i) -= p_.viscous_friction[static_cast<size_t>(i)] * v(i);
  if (n_ == 2) {
    const Eigen::MatrixXd M = mass_matrix(q);
    const double det = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0);
    Eigen::VectorXd a(2);
    a(0) = (M(1, 1) * rhs(0) - M(0, 1) * rhs(1)) / det;
    a(1) = (M(0, 0) * rhs(1) - M(1, 0) * rhs(0)) / det;
    return a;
  }
  return mass_matrix(q).llt().solve(rhs);
}

void PlanarArm::acceleration(const double* q, const double* v, const double* tau,
                             double* out) const {
  if (!closed_form_) {
    const Eigen::VectorXd a = acceleration(Eigen::Map<const Eigen::VectorXd>(q, n_),
                                           Eigen::Map<const Eigen::VectorXd>(v, n_),
                                           Eigen::Map<const Eigen::VectorXd>(tau, n_));
    for (int i = 0; i < n_; ++i) out[i] = a(i);
    return;
  }
  const double m1 = p_.mass[0], m2 = p_.mass[1], mp = p_.payload;
  const double l1 = p_.length[0], l2 = p_.length[1], r1 = p_.com[0], r2 = p_.com[1];
  const double i2 = p_.inertia[1] + m2 * r2 * r2 + mp * l2 * l2;
  const double w2 = m2 * r2 + mp * l2;
  const double s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double k = l1 * w2 * c2, h = l1 * w2 * s2;
  const double M11 = p_.inertia[0] + m1 * r1 * r1 + (m2 + mp) * l1 * l1 + i2 + 2.0 * k;
  const double M12 = i2 + k, M22 = i2;
  const double c12 = std::cos(q[0] + q[1]);
  const double g2 = p_.gravity * w2 * c12;
  const double g1 = p_.gravity * (m1 * r1 + (m2 + mp) * l1) * std::cos(q[0]) + g2;
  double b1 = tau[0] + h * (2.0 * v[0] * v[1] + v[1] * v[1]) - g1;
  double b2 = tau[1] - h * v[0] * v[0] - g2;
  if (!p_.viscous_friction.empty()) {
    b1 -= p_.viscous_friction[0] * v[0];
    b2 -= p_.viscous_friction[1] * v[1];
  }
  const double det = M11 * M22 - M12 * M12;
  out[0] = (M22 * b1 - M12 * b2) / det;
  out[1] = (M11 * b2 - M12 * b1) / det;
}

double PlanarArm::kinetic_energy(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const {
  return 0.5 * v.dot(mass_matrix(q) * v);
}

double PlanarArm::potential_energy(const Eigen::VectorXd& q) const {
  double phi = 0.0, y = 0.0, pe = 0.0;
  for (int k = 0; k < n_; ++k) {
    phi += q(k);
    const size_t K = static_cast<size_t>(k);
    pe += p_.mass[K] * p_.gravity * (y + p_.com[K] * std::sin(phi));
    y += p_.length[K] * std::sin(phi);
  }
  pe += p_.payload * p_.gravity * y;
  return pe;
}

namespace {

class PlanarDynamics final : public RobotDynamics {
 public:
  explicit PlanarDynamics(const PlanarArm& arm)
      : arm_(arm), n_(arm.dof()), M_(n_, n_), h_(n_), llt_(n_) {}
  void mass_matrix(const double* q, double* M) override {
    Eigen::Map<Eigen::MatrixXd>(M, n_, n_) = arm_.mass_matrix(vec(q));
  }
  void bias(const double* q, const double* dq, double* h) override {
    Eigen::Map<Eigen::VectorXd>(h, n_) = arm_.coriolis(vec(q), vec(dq)) + arm_.gravity(vec(q));
  }
  void gravity(const double* q, double* g) override {
    Eigen::Map<Eigen::VectorXd>(g, n_) = arm_.gravity(vec(q));
  }
  void acceleration(const double* q, const double* dq, const double* tau, double* ddq) override {
    if (arm_.uses_closed_form()) {
      arm_.acceleration(q, dq, tau, ddq);
      return;
    }
    // One set of link directions for the N + 1 Newton–Euler passes, no allocation.
    const ArmParameters& p = arm_.parameters();
    work_.set_configuration(p, q);
    planar_rnea(p, work_, dq, nullptr, p.gravity, h_.data());
    planar_rnea_mass_matrix(p, work_, M_.data());
    for (int i = 0; i < n_; ++i) {
      h_(i) = tau[i] - h_(i);
      if (!p.viscous_friction.empty()) h_(i) -= p.viscous_friction[static_cast<size_t>(i)] * dq[i];
    }
    llt_.compute(M_);
    Eigen::Map<Eigen::VectorXd>(ddq, n_) = llt_.solve(h_);
  }
  double potential_energy(const double* q) override { return arm_.potential_energy(vec(q)); }

 private:
  Eigen::Map<const Eigen::VectorXd> vec(const double* x) const {
    return Eigen::Map<const Eigen::VectorXd>(x, n_);
  }
  const PlanarArm& arm_;
  int n_;
  PlanarRneaWork work_;
  Eigen::MatrixXd M_;
  Eigen::VectorXd h_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

class PlanarBackend final : public RobotBackend {
 public:
  explicit PlanarBackend(PlanarArm arm) : arm_(std::move(arm)) {}
  std::unique_ptr<RobotDynamics> make_dynamics() const override {
    return std::make_unique<PlanarDynamics>(arm_);
  }
  Expected<std::shared_ptr<const RobotBackend>> with_payload(double kg) const override {
    ArmParameters p = arm_.parameters();
    p.payload = kg;
    auto arm = PlanarArm::create(p);
    if (!arm) return arm.error();
    return std::shared_ptr<const RobotBackend>(std::make_shared<PlanarBackend>(std::move(*arm)));
  }
  Expected<std::shared_ptr<const RobotBackend>> with_inertial_scales(
      const InertialScales& s) const override {
    ArmParameters p = arm_.parameters();
    for (size_t i = 0; i < s.mass.size(); ++i) p.mass[i] *= s.mass[i];
    for (size_t i = 0; i < s.com.size(); ++i) p.com[i] *= s.com[i];
    for (size_t i = 0; i < s.inertia.size(); ++i) p.inertia[i] *= s.inertia[i];
    return rebuilt(p);
  }
  Expected<std::shared_ptr<const RobotBackend>> with_damping(
      const std::vector<double>& b) const override {
    ArmParameters p = arm_.parameters();
    p.viscous_friction = b;
    return rebuilt(p);
  }

 private:
  static Expected<std::shared_ptr<const RobotBackend>> rebuilt(const ArmParameters& p) {
    auto arm = PlanarArm::create(p);
    if (!arm) return arm.error();
    return std::shared_ptr<const RobotBackend>(std::make_shared<PlanarBackend>(std::move(*arm)));
  }
  PlanarArm arm_;
};

}  // namespace

Expected<RobotModel> make_planar_robot(const ArmParameters& params, const std::string& name) {
  auto arm = PlanarArm::create(params);
  if (!arm) return arm.error();
  std::vector<JointInfo> joints(static_cast<size_t>(arm->dof()));
  for (size_t i = 0; i < joints.size(); ++i) {
    joints[i].name = fmt::format("joint{}", i + 1);
    if (!params.viscous_friction.empty()) joints[i].damping = params.viscous_friction[i];
  }
  const std::string source =
      arm->dof() == 2 && !params.force_general_algorithm
          ? "planar two-link arm, closed form (section IV-A)"
          : fmt::format("planar {}-link arm, recursive Newton-Euler", arm->dof());
  return RobotModel(name, source, std::move(joints), params.payload,
                    std::make_shared<PlanarBackend>(std::move(*arm)));
}

}  // namespace ermcsi
