#include "ermcsi/sim/arm.h"

#include <fmt/format.h>

#include <cmath>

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

// General N: the Lagrangian of point masses (centres of mass and the payload) plus link
// rotational inertias. With absolute link angles φ_k = θ_1 + … + θ_k, the position of a point
// on link k is p = Σ_j c_j e(φ_j), so its Jacobian column i is Σ_{j >= i} c_j e⊥(φ_j) and the
// velocity-product acceleration (θ̈ = 0) is −Σ_j c_j φ̇_j² e(φ_j); then
// M = Σ m Jᵀ J + Σ J_k J_ωkᵀ J_ωk, C θ̇ = Σ m Jᵀ (J̇ θ̇) (the J_ω are constant) and
// g = Σ m g J_yᵀ. O(N²) per point, O(N³) overall: ample for N <= 16.
namespace {

struct PointTerms {
  Eigen::MatrixXd M;
  Eigen::VectorXd h, g;
};

PointTerms general_terms(const ArmParameters& p, const Eigen::VectorXd& q,
                         const Eigen::VectorXd* v, bool want_m) {
  const int n = p.dof();
  Eigen::VectorXd phi(n), phid(n);
  double acc = 0.0, accd = 0.0;
  for (int k = 0; k < n; ++k) {
    acc += q(k);
    phi(k) = acc;
    if (v) accd += (*v)(k);
    phid(k) = accd;
  }
  PointTerms out;
  out.M = Eigen::MatrixXd::Zero(n, n);
  out.h = Eigen::VectorXd::Zero(n);
  out.g = Eigen::VectorXd::Zero(n);
  // Point k in [0, n): centre of mass of link k; point n: the payload at the tip.
  for (int k = 0; k <= n; ++k) {
    const double mass = k < n ? p.mass[static_cast<size_t>(k)] : p.payload;
    if (mass == 0.0 && k == n) continue;
    const int last = k < n ? k : n - 1;  // the last link whose angle moves this point
    std::vector<double> c(static_cast<size_t>(last) + 1);
    for (int j = 0; j <= last; ++j)
      c[static_cast<size_t>(j)] = (j < k || k == n) ? p.length[static_cast<size_t>(j)]
                                                    : p.com[static_cast<size_t>(k)];
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2, n);
    for (int i = 0; i <= last; ++i)
      for (int j = i; j <= last; ++j) {
        J(0, i) -= c[static_cast<size_t>(j)] * std::sin(phi(j));
        J(1, i) += c[static_cast<size_t>(j)] * std::cos(phi(j));
      }
    if (want_m) out.M.noalias() += mass * J.transpose() * J;
    out.g += mass * p.gravity * J.row(1).transpose();
    if (v) {
      Eigen::Vector2d a = Eigen::Vector2d::Zero();
      for (int j = 0; j <= last; ++j) {
        const double w2 = phid(j) * phid(j);
        a(0) -= c[static_cast<size_t>(j)] * w2 * std::cos(phi(j));
        a(1) -= c[static_cast<size_t>(j)] * w2 * std::sin(phi(j));
      }
      out.h.noalias() += mass * J.transpose() * a;
    }
  }
  if (want_m)
    for (int k = 0; k < n; ++k)  // J_ωk = [1 … 1 0 … 0] (k+1 ones)
      out.M.topLeftCorner(k + 1, k + 1).array() += p.inertia[static_cast<size_t>(k)];
  return out;
}

}  // namespace

Eigen::MatrixXd PlanarArm::mass_matrix(const Eigen::VectorXd& q) const {
  if (!closed_form_) return general_terms(p_, q, nullptr, true).M;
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
  if (!closed_form_) return general_terms(p_, q, &v, false).h;
  const double h = p_.length[0] * (p_.mass[1] * p_.com[1] + p_.payload * p_.length[1]) *
                   std::sin(q(1));
  Eigen::VectorXd c(2);
  c(0) = -h * (2.0 * v(0) * v(1) + v(1) * v(1));
  c(1) = h * v(0) * v(0);
  return c;
}

Eigen::VectorXd PlanarArm::gravity(const Eigen::VectorXd& q) const {
  if (!closed_form_) return general_terms(p_, q, nullptr, false).g;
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

}  // namespace ermcsi
