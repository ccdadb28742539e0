#include "ermcsi/design/lyapunov.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "ermcsi/core/checks.h"

namespace ermcsi {
namespace {

using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Real Schur factors M = U T Uᵀ and the diagonal block structure of T.
struct SchurFactors {
  Eigen::MatrixXd U, T;
  std::vector<int> start, size;
};

Expected<SchurFactors> real_schur(const Eigen::MatrixXd& M) {
  Eigen::RealSchur<Eigen::MatrixXd> schur(M);
  if (schur.info() != Eigen::Success)
    return numerical_failure("Lyapunov solve: the real Schur decomposition did not converge");
  SchurFactors f{schur.matrixU(), schur.matrixT(), {}, {}};
  const int n = static_cast<int>(M.rows());
  // Eigen writes exact zeros below the diagonal between blocks, so a non-zero subdiagonal
  // entry marks a 2x2 block of a complex pair.
  for (int i = 0; i < n;) {
    const int s = (i + 1 < n && f.T(i + 1, i) != 0.0) ? 2 : 1;
    f.start.push_back(i);
    f.size.push_back(s);
    i += s;
  }
  return f;
}

// Solves Mᵀ X + X M = F for a general (not necessarily symmetric) F, given the Schur factors of
// M: with Z = Uᵀ X U it becomes Tᵀ Z + Z T = Uᵀ F U, solved block by block in increasing (k, l)
// order because Tᵀ is block lower and T block upper triangular.
Expected<Eigen::MatrixXd> solve_schur(const SchurFactors& f, const Eigen::MatrixXd& F) {
  const Eigen::MatrixXd& T = f.T;
  const Eigen::MatrixXd Y = f.U.transpose() * F * f.U;
  const int n = static_cast<int>(T.rows());
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n, n);
  const double scale = std::max(T.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
  // Fixed-size scratch (blocks are at most 2x2, systems at most 4x4): no heap traffic in the
  // O(blocks²) loop.
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 2, 2>;
  using Kron = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
  using KronVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;
  for (std::size_t bk = 0; bk < f.start.size(); ++bk) {
    const int k0 = f.start[bk], p = f.size[bk];
    const Small Tkk = T.block(k0, k0, p, p);
    for (std::size_t bl = 0; bl < f.start.size(); ++bl) {
      const int l0 = f.start[bl], q = f.size[bl];
      const Small Tll = T.block(l0, l0, q, q);
      Small R = Y.block(k0, l0, p, q);
      if (k0 > 0) R.noalias() -= T.block(0, k0, k0, p).transpose() * Z.block(0, l0, k0, q);
      if (l0 > 0) R.noalias() -= Z.block(k0, 0, p, l0) * T.block(0, l0, l0, q);
      // Tkkᵀ W + W Tll = R as a (pq) x (pq) Kronecker system: vec(TkkᵀW) = (I_q ⊗ Tkkᵀ) vec W,
      // vec(W Tll) = (Tllᵀ ⊗ I_p) vec W.
      const int pq = p * q;
      Kron K = Kron::Zero(pq, pq);
      for (int c = 0; c < q; ++c) K.block(c * p, c * p, p, p) += Tkk.transpose();
      for (int r = 0; r < q; ++r)
        for (int c = 0; c < q; ++c)
          for (int i = 0; i < p; ++i) K(r * p + i, c * p + i) += Tll(c, r);
      const Eigen::FullPivLU<Kron> lu(K);
      const double min_pivot = lu.matrixLU().diagonal().cwiseAbs().minCoeff();
      if (!(min_pivot > 4.0 * kEps * scale))
        return numerical_failure(fmt::format(
            "Lyapunov solve: the operator AᵀX + XA is singular to working precision (an "
            "eigenvalue pair with λ_i + λ_j ≈ 0, pivot {:.3g} vs ‖T‖ {:.3g})",
            min_pivot, scale));
      const KronVec w = lu.solve(Eigen::Map<const KronVec>(R.data(), pq));
      Z.block(k0, l0, p, q) = Eigen::Map<const Small>(w.data(), p, q);
    }
  }
  return Eigen::MatrixXd(f.U * Z * f.U.transpose());
}

// AᵀP + PA + Q in long double, so that refinement sees the true rounding of P.
Eigen::MatrixXd residual_long(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P,
                              const Eigen::MatrixXd& Q) {
  const LMatrix Al = A.cast<long double>(), Pl = P.cast<long double>();
  const LMatrix R = Al.transpose() * Pl + Pl * Al + Q.cast<long double>();
  return R.cast<double>();
}

double vec_norm1(const Eigen::MatrixXd& X) { return X.cwiseAbs().sum(); }

// Hager/Higham estimate of ‖Ω⁻¹‖₁ for the vec operator Ω(X) = AᵀX + XA (LAPACK DLACON
// scheme, plus Higham's alternating-sign test vector). Ω⁻ᵀ is Y ↦ solution of AY + YAᵀ = ·,
// i.e. the same equation for Aᵀ, hence the second Schur factorisation.
Expected<double> estimate_inverse_norm1(const SchurFactors& fa, const SchurFactors& fat, int n) {
  const int N = n * n;
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(n, n, 1.0 / N);
  double estimate = 0.0;
  int last_j = -1;
  for (int iter = 0; iter < 5; ++iter) {
    auto y = solve_schur(fa, x);
    if (!y) return y.error();
    estimate = std::max(estimate, vec_norm1(*y));
    const Eigen::MatrixXd xi = y->unaryExpr([](double v) { return v >= 0.0 ? 1.0 : -1.0; });
    auto z = solve_schur(fat, xi);
    if (!z) return z.error();
    Eigen::Index r = 0, c = 0;
    const double zmax = z->cwiseAbs().maxCoeff(&r, &c);
    const int j = static_cast<int>(c * n + r);
    if (iter > 0 && (zmax <= (z->cwiseProduct(x)).sum() || j == last_j)) break;
    last_j = j;
    x.setZero();
    x(r, c) = 1.0;
  }
  Eigen::MatrixXd b(n, n);
  for (int idx = 0; idx < N; ++idx)
    b(idx % n, idx / n) = (idx % 2 == 0 ? 1.0 : -1.0) * (1.0 + (N > 1 ? double(idx) / (N - 1) : 0.0));
  auto yb = solve_schur(fa, b);
  if (!yb) return yb.error();
  return std::max(estimate, 2.0 * vec_norm1(*yb) / (3.0 * N));
}

Eigen::MatrixXd kronecker_operator(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  // vec(AᵀX) = (I ⊗ Aᵀ) vec X, vec(XA) = (Aᵀ ⊗ I) vec X (column-major vec).
  for (int c = 0; c < n; ++c) K.block(c * n, c * n, n, n) += A.transpose();
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      K.block(r * n, c * n, n, n) += A(c, r) * Eigen::MatrixXd::Identity(n, n);
  return K;
}

Status validate_inputs(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  if (A.rows() == 0 || A.rows() != A.cols())
    return invalid_input(fmt::format("A: must be square and non-empty, got {}x{}", A.rows(),
                                     A.cols()));
  if (Q.rows() != A.rows() || Q.cols() != A.cols())
    return invalid_input(fmt::format("Q: size {}x{} does not match A ({}x{})", Q.rows(),
                                     Q.cols(), A.rows(), A.cols()));
  if (!A.allFinite()) return invalid_input("A: has a non-finite entry");
  if (!Q.allFinite()) return invalid_input("Q: has a non-finite entry");
  const double asym = (Q - Q.transpose()).norm();
  if (asym > 1e-12 * Q.norm())
    return invalid_input(fmt::format(
        "Q: not symmetric (‖Q − Qᵀ‖_F/‖Q‖_F = {:.3g}, allowed 1e-12)", asym / Q.norm()));
  return Status::Ok();
}

}  // namespace

Status LyapunovOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("refinement_steps", refinement_steps, 0, 5));
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("kronecker_max_order", kronecker_max_order, 0, 40));
  return Status::Ok();
}

Expected<LyapunovSolution> solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                          const LyapunovOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(validate_inputs(A, Q));
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());

  auto fa = real_schur(A);
  if (!fa) return fa.error();
  auto X = solve_schur(*fa, -Qs);
  if (!X) return X.error();
  LyapunovSolution s;
  for (int step = 0; step < options.refinement_steps; ++step) {
    auto dX = solve_schur(*fa, -residual_long(A, *X, Qs));
    if (!dX) return dX.error();
    *X += *dX;
    s.refinement_steps = step + 1;
  }
  const double xnorm = X->norm();
  s.symmetry_error = xnorm > 0.0 ? (*X - X->transpose()).norm() / xnorm : 0.0;
  s.P = 0.5 * (*X + X->transpose());
  s.residual = residual_long(A, s.P, Qs).norm();
  const double pnorm = s.P.norm();
  const double denom = 2.0 * A.norm() * pnorm + Qs.norm();
  s.relative_residual = denom > 0.0 ? s.residual / denom : 0.0;

  double inverse_norm = 0.0;
  if (n <= options.kronecker_max_order) {
    Eigen::BDCSVD<Eigen::MatrixXd> svd(kronecker_operator(A));
    const Eigen::VectorXd sv = svd.singularValues();
    s.sep = sv(sv.size() - 1);
    s.kronecker_condition = s.sep > 0.0 ? sv(0) / s.sep : std::numeric_limits<double>::infinity();
    s.condition_method = "kronecker-svd";
    inverse_norm = s.sep > 0.0 ? 1.0 / s.sep : std::numeric_limits<double>::infinity();
  } else {
    auto fat = real_schur(A.transpose());
    if (!fat) return fat.error();
    auto est = estimate_inverse_norm1(*fa, *fat, n);
    if (!est) return est.error();
    inverse_norm = *est;
    s.sep = inverse_norm > 0.0 ? 1.0 / inverse_norm : 0.0;
    s.condition_method = "1-norm estimate";
  }
  s.condition = pnorm > 0.0 ? inverse_norm * denom / pnorm : inverse_norm * 2.0 * A.norm();
  return s;
}

Status LyapOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(solver.Validate());
  return require_in_range("residual_tolerance", residual_tolerance, 0.0, 1e-3, true, false);
}

Expected<LyapResult> lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                          const LyapOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(validate_inputs(A, Q));
  LyapResult r;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
  if (eig.info() != Eigen::Success)
    return numerical_failure("lyap: the eigenvalues of A did not converge");
  r.eigenvalues = eig.eigenvalues();
  r.spectral_abscissa = r.eigenvalues.real().maxCoeff();
  r.hurwitz = r.spectral_abscissa < 0.0;
  auto s = solve_lyapunov(A, Q, options.solver);
  if (!s) return s.error();
  r.solution = std::move(*s);
  const LyapunovSolution& p = r.solution;
  r.min_eig_P = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p.P, Eigen::EigenvaluesOnly)
                    .eigenvalues()
                    .minCoeff();
  const int n = static_cast<int>(A.rows());
  const double pnorm = p.P.norm();
  // R is formed in long double from the double P̂: its own error is at most ~2n u_ld per term.
  const double r_rounding = 2.0 * n * std::numeric_limits<long double>::epsilon() *
                            (2.0 * A.norm() * pnorm + Q.norm());
  r.forward_error_bound_rigorous = p.condition_method == "kronecker-svd";
  const double scale = r.forward_error_bound_rigorous ? 1.0 : static_cast<double>(n);
  r.forward_error_bound = pnorm > 0.0 && p.sep > 0.0
                              ? scale * (p.residual + r_rounding) / (p.sep * pnorm)
                              : (pnorm > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
  r.residual_tolerance = options.residual_tolerance;
  r.residual_ok = p.relative_residual <= options.residual_tolerance;
  if (!r.hurwitz)
    r.reason = fmt::format("A is not Hurwitz: max Re λ(A) = {:.6g} >= 0 (P solves the equation "
                           "but is no Lyapunov certificate)",
                           r.spectral_abscissa);
  else if (!r.residual_ok)
    r.reason = fmt::format("relative residual {:.3g} exceeds the tolerance {:.3g}",
                           p.relative_residual, options.residual_tolerance);
  return r;
}

std::string LyapResult::FullReport() const {
  const LyapunovSolution& s = solution;
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, "  ", "\n", "  [", "]");
  std::ostringstream os;
  os << fmt::format("Aᵀ P + P A = −Q, n = {} (MATLAB: P = lyap(A', Q))\n", s.P.rows());
  os << fmt::format("A Hurwitz: {} (max Re λ(A) = {:.6g})\n", hurwitz ? "yes" : "NO",
                    spectral_abscissa);
  os << "\nP =\n" << s.P.format(fmt) << "\n\n";
  os << fmt::format("λ_min(P) = {:.6g} ({})\n", min_eig_P,
                    min_eig_P > 0.0 ? "P positive definite" : "P not positive definite");
  os << fmt::format("residual ‖AᵀP + PA + Q‖_F = {:.3g}, relative {:.3g} (tolerance {:.3g}: {})\n",
                    s.residual, s.relative_residual, residual_tolerance,
                    residual_ok ? "pass" : "FAIL");
  os << fmt::format("condition estimate {:.3g} ({}), sep(Aᵀ, −A) = {:.3g}, symmetry error {:.3g}\n",
                    s.condition, s.condition_method, s.sep, s.symmetry_error);
  os << fmt::format("forward error ‖P̂ − P‖_F / ‖P̂‖_F <= {:.3g} ({})\n", forward_error_bound,
                    forward_error_bound_rigorous ? "bound, exact sep" : "estimate");
  os << (passed() ? "result: P solves the equation; A is Hurwitz\n"
                  : "result: FAILED: " + reason + "\n");
  return os.str();
}

Expected<Eigen::MatrixXd> solve_lyapunov_kronecker(const Eigen::MatrixXd& A,
                                                   const Eigen::MatrixXd& Q) {
  ERMCSI_RETURN_IF_ERROR(validate_inputs(A, Q));
  const int n = static_cast<int>(A.rows());
  ERMCSI_RETURN_IF_ERROR(require_int_in_range("A order (Kronecker method)", n, 1, 30));
  const LMatrix K = kronecker_operator(A).cast<long double>();
  Eigen::FullPivLU<LMatrix> lu(K);
  if (!lu.isInvertible())
    return numerical_failure("Lyapunov solve (Kronecker): the operator is singular");
  const LMatrix q = (-Q).cast<long double>();
  const Eigen::Matrix<long double, Eigen::Dynamic, 1> rhs =
      Eigen::Map<const Eigen::Matrix<long double, Eigen::Dynamic, 1>>(q.data(), n * n);
  Eigen::Matrix<long double, Eigen::Dynamic, 1> v = lu.solve(rhs);
  // One refinement step in long double: the LU solve alone loses cond(K) digits of the
  // extended precision; the refinement recovers most of them.
  v += lu.solve(rhs - K * v);
  const LMatrix P = Eigen::Map<const LMatrix>(v.data(), n, n);
  return Eigen::MatrixXd(P.cast<double>());
}

}  // namespace ermcsi
