#include "ermcsi/verify/spr.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "ermcsi/core/checks.h"

namespace ermcsi {
namespace {

using cd = std::complex<double>;

double min_eig_hermitian(const Eigen::MatrixXcd& H) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> es(H, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

double min_eig_symmetric(const Eigen::MatrixXd& H) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff();
}

// Positive definiteness decided on the unit-diagonal scaling D H D, D = diag(H_ii^(-1/2)), as
// Cholesky does (Demmel): scale-invariant, so a block-diagonal H whose joints differ by many
// orders of magnitude is judged block by block rather than against the largest entry. Each
// diagonal entry must also exceed its own rounding level `noise(i)`.
template <typename Matrix, typename Noise>
bool positive_definite_scaled(const Matrix& H, const Noise& noise, double tol) {
  const Eigen::Index p = H.rows();
  Eigen::VectorXd d(p);
  for (Eigen::Index i = 0; i < p; ++i) {
    const double hii = std::real(H(i, i));
    if (!(hii > tol * noise(i))) return false;
    d(i) = 1.0 / std::sqrt(hii);
  }
  Matrix S = H;
  for (Eigen::Index i = 0; i < p; ++i)
    for (Eigen::Index j = 0; j < p; ++j) S(i, j) *= d(i) * d(j);
  Eigen::SelfAdjointEigenSolver<Matrix> es(S, Eigen::EigenvaluesOnly);
  return es.eigenvalues().minCoeff() > tol;
}

}  // namespace

Status SprCheckOptions::Validate() const {
  if (omega_min) ERMCSI_RETURN_IF_ERROR(require_greater("omega_min", *omega_min, 0.0));
  if (omega_max) ERMCSI_RETURN_IF_ERROR(require_greater("omega_max", *omega_max, 0.0));
  if (omega_min && omega_max && !(*omega_min < *omega_max))
    return invalid_input(fmt::format("omega_min: value {} must be below omega_max ({})",
                                     format_number(*omega_min), format_number(*omega_max)));
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("points_per_decade", points_per_decade, 10, 10000));
  ERMCSI_RETURN_IF_ERROR(
      require_in_range("relative_tolerance", relative_tolerance, 0.0, 1e-3, true, false));
  if (D && !D->allFinite()) return invalid_input("D: has a non-finite entry");
  return Status::Ok();
}

bool SprVerdict::weighted_constant() const {
  // For a relative-degree-1 G, λ_min(He G(jω)) is ~(ω_c/ω)² times ‖G(jω)‖ at high ω: He G is the
  // small real part left after G + Gᴴ cancels the large imaginary one, so its rounding is about
  // ε (ω/ω_c)² relative (2.9e-8 at the paper's ω_max = 1e4 ω_c). A genuine variation (d ≠ 1 in
  // section IV-C) is O(1).
  const double ratio = omega_max / omega_scale;
  const double tol = 100.0 * std::numeric_limits<double>::epsilon() * (1.0 + ratio * ratio);
  return std::isfinite(min_weighted_eig) && min_weighted_eig > 0.0 &&
         max_weighted_eig - min_weighted_eig <= tol * max_weighted_eig;
}

std::string SprVerdict::BriefReport() const {
  if (spr && weighted_constant())
    return fmt::format(
        "SPR: yes (max Re λ(A) = {:.6g}; min λ(He G(jω)) = {:.6g} at ω = {:.6g} rad/s over {} "
        "points; (1 + (ω/ω_c)²) λ_min(He G) = {:.6g} at every point; lim ω² λ_min(He G) = {:.6g})",
        spectral_abscissa, min_eig, min_eig_omega, grid_points, min_weighted_eig, limit_min_eig);
  if (spr)
    return fmt::format(
        "SPR: yes (max Re λ(A) = {:.6g}; min λ(He G(jω)) = {:.6g} at ω = {:.6g} rad/s over {} "
        "points; weighted min {:.6g} at ω = {:.6g}; lim ω² λ_min(He G) = {:.6g})",
        spectral_abscissa, min_eig, min_eig_omega, grid_points, min_weighted_eig,
        min_weighted_omega, limit_min_eig);
  return "SPR: no (" + reason + ")";
}

Expected<SprVerdict> check_spr(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                               const Eigen::MatrixXd& C, const SprCheckOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  const Eigen::Index n = A.rows(), p = B.cols();
  if (n == 0 || A.cols() != n)
    return invalid_input(fmt::format("A: must be square and non-empty, got {}x{}", A.rows(),
                                     A.cols()));
  if (B.rows() != n || p == 0)
    return invalid_input(fmt::format("B: size {}x{} does not fit A ({}x{})", B.rows(), B.cols(),
                                     n, n));
  if (C.rows() != p || C.cols() != n)
    return invalid_input(fmt::format(
        "C: size {}x{} must be {}x{} (SPR needs a square transfer matrix)", C.rows(), C.cols(),
        p, n));
  if (options.D && (options.D->rows() != p || options.D->cols() != p))
    return invalid_input(fmt::format("D: size {}x{} must be {}x{}", options.D->rows(),
                                     options.D->cols(), p, p));
  if (!A.allFinite()) return invalid_input("A: has a non-finite entry");
  if (!B.allFinite()) return invalid_input("B: has a non-finite entry");
  if (!C.allFinite()) return invalid_input("C: has a non-finite entry");

  SprVerdict v;
  const Eigen::MatrixXd D = options.D ? *options.D : Eigen::MatrixXd::Zero(p, p);
  const double tol = options.relative_tolerance;

  Eigen::ComplexSchur<Eigen::MatrixXd> schur(A);
  if (schur.info() != Eigen::Success)
    return numerical_failure("SPR check: the Schur decomposition of A did not converge");
  const Eigen::MatrixXcd& T = schur.matrixT();
  const Eigen::VectorXcd lambda = T.diagonal();
  v.spectral_abscissa = lambda.real().maxCoeff();
  v.hurwitz = v.spectral_abscissa < 0.0;
  const double radius = lambda.cwiseAbs().maxCoeff();
  v.omega_scale = radius > 0.0 ? radius : 1.0;

  // (3): behaviour at infinity.
  const Eigen::MatrixXd Dh = 0.5 * (D + D.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> des(Dh);
  const double dnorm = D.norm();
  v.feedthrough_min_eig = des.eigenvalues().minCoeff();
  const Eigen::MatrixXd CB = C * B, CAB = C * A * B;
  std::string limit_reason;
  if (dnorm > 0.0 && v.feedthrough_min_eig > tol * dnorm) {
    v.limit_ok = true;  // He D ≻ 0: the limit is a positive constant
  } else if (v.feedthrough_min_eig < -tol * std::max(dnorm, 1.0)) {
    limit_reason = fmt::format("He[D] has eigenvalue {:.6g} < 0", v.feedthrough_min_eig);
  } else {
    // Null space M of He D (all of R^p when D = 0).
    std::vector<Eigen::Index> cols;
    for (Eigen::Index i = 0; i < p; ++i)
      if (des.eigenvalues()(i) <= tol * std::max(dnorm, 1.0)) cols.push_back(i);
    Eigen::MatrixXd M(p, static_cast<Eigen::Index>(cols.size()));
    for (std::size_t i = 0; i < cols.size(); ++i)
      M.col(static_cast<Eigen::Index>(i)) = des.eigenvectors().col(cols[i]);
    const Eigen::MatrixXd cb = M.transpose() * CB * M;
    const double cbn = cb.norm();
    v.cb_asymmetry = cbn > 0.0 ? (cb - cb.transpose()).norm() / cbn : 0.0;
    const Eigen::MatrixXd L = -0.5 * M.transpose() * (CAB + CAB.transpose()) * M;
    v.limit_min_eig = min_eig_symmetric(L);
    // Rounding level of each diagonal entry of L: componentwise bound |M|ᵀ|C||A||B||M|.
    const Eigen::MatrixXd noise = M.cwiseAbs().transpose() * C.cwiseAbs() * A.cwiseAbs() *
                                  B.cwiseAbs() * M.cwiseAbs();
    if (cbn > 0.0 && v.cb_asymmetry > 1e4 * tol)
      limit_reason = fmt::format(
          "C B is not symmetric (relative asymmetry {:.3g}), so He[G(jω)] has an indefinite "
          "1/ω term at high frequency",
          v.cb_asymmetry);
    else if (L.rows() == 0 ||
             !positive_definite_scaled(L, [&](Eigen::Index i) { return noise(i, i); }, tol))
      limit_reason = fmt::format("lim ω² λ_min(He G(jω)) = {:.6g} is not positive (needs "
                                 "−He[C A B] ≻ 0)",
                                 v.limit_min_eig);
    else
      v.limit_ok = true;
  }

  if (!v.hurwitz) {
    for (Eigen::Index i = 0; i < lambda.size(); ++i)
      if (lambda(i).real() >= 0.0) {
        v.reason = fmt::format("A is not Hurwitz: eigenvalue {:.6g}{:+.6g}i has real part >= 0",
                               lambda(i).real(), lambda(i).imag());
        break;
      }
    return v;
  }

  // (2): the grid. G(jω) = (C U) (jωI − T)⁻¹ (Uᴴ B) + D costs one triangular solve per point.
  v.omega_min = options.omega_min.value_or(v.omega_scale * 1e-4);
  v.omega_max = options.omega_max.value_or(v.omega_scale * 1e4);
  if (!(v.omega_min < v.omega_max))
    return invalid_input(fmt::format("omega_min: value {} must be below omega_max ({})",
                                     format_number(v.omega_min), format_number(v.omega_max)));
  std::vector<double> omegas{0.0};
  const double decades = std::log10(v.omega_max / v.omega_min);
  const int count = std::max(2, static_cast<int>(std::ceil(decades * options.points_per_decade)) + 1);
  for (int i = 0; i < count; ++i)
    omegas.push_back(v.omega_min * std::pow(10.0, decades * i / (count - 1)));
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    for (double w : {std::abs(lambda(i)), std::abs(lambda(i).imag())})
      if (w >= v.omega_min && w <= v.omega_max) omegas.push_back(w);
  std::sort(omegas.begin(), omegas.end());
  omegas.erase(std::unique(omegas.begin(), omegas.end()), omegas.end());

  const Eigen::MatrixXcd CU = C.cast<cd>() * schur.matrixU();
  const Eigen::MatrixXcd UB = schur.matrixU().adjoint() * B.cast<cd>();
  const Eigen::MatrixXcd Dc = D.cast<cd>();
  v.frequency_ok = true;
  v.min_eig = std::numeric_limits<double>::infinity();
  v.min_weighted_eig = std::numeric_limits<double>::infinity();
  v.max_weighted_eig = -std::numeric_limits<double>::infinity();
  std::string freq_reason;
  for (double w : omegas) {
    Eigen::MatrixXcd M = -T;
    M.diagonal().array() += cd(0.0, w);
    const Eigen::MatrixXcd X = M.triangularView<Eigen::Upper>().solve(UB);
    const Eigen::MatrixXcd G = CU * X + Dc;
    const double e = min_eig_hermitian(0.5 * (G + G.adjoint()));
    const double weighted = (1.0 + (w / v.omega_scale) * (w / v.omega_scale)) * e;
    if (w == 0.0) v.dc_min_eig = e;
    if (options.keep_samples && w > 0.0) {
      v.sample_omega.push_back(w);
      v.sample_min_eig.push_back(e);
    }
    if (e < v.min_eig) {
      v.min_eig = e;
      v.min_eig_omega = w;
    }
    if (weighted < v.min_weighted_eig) {
      v.min_weighted_eig = weighted;
      v.min_weighted_omega = w;
    }
    v.max_weighted_eig = std::max(v.max_weighted_eig, weighted);
    const auto noise = [&](Eigen::Index i) { return std::abs(G(i, i)); };
    if (v.frequency_ok && !positive_definite_scaled(Eigen::MatrixXcd(0.5 * (G + G.adjoint())),
                                                    noise, tol)) {
      v.frequency_ok = false;
      freq_reason = fmt::format("λ_min(He G(jω)) = {:.6g} is not positive at ω = {:.6g} rad/s",
                                e, w);
    }
  }
  v.grid_points = static_cast<int>(omegas.size());
  v.spr = v.hurwitz && v.frequency_ok && v.limit_ok;
  if (!v.frequency_ok)
    v.reason = freq_reason;
  else if (!v.limit_ok)
    v.reason = limit_reason;
  return v;
}

}  // namespace ermcsi
