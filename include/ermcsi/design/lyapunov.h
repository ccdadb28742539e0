// Continuous-time Lyapunov equation Aᵀ P + P A = −Q (eq. 14) by the Bartels–Stewart method on
// Eigen's real Schur form. Eigen 3.4 has no Lyapunov/Sylvester solver of its own (its
// unsupported MatrixFunctions module has none either), so the quasi-triangular back substitution
// is implemented here, in the style of SLICOT SB03MY, with 1x1/2x2 diagonal blocks.
#pragma once

#include <Eigen/Dense>
#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Options of solve_lyapunov.
struct LyapunovOptions {
  /// Steps of iterative refinement, [0, 5]: the residual is formed in long double and the
  /// correction solved with the same Schur factors. One step brings well-conditioned problems
  /// to ~1 ulp relative accuracy.
  int refinement_steps = 1;
  /// Largest order n for which the condition is computed exactly from the SVD of the n² x n²
  /// Kronecker operator, [0, 40]; above it, Hager/Higham 1-norm estimation is used (as SLICOT
  /// SB03QD does via DLACN2).
  int kronecker_max_order = 16;

  Status Validate() const;
};

/// The solution and its accuracy evidence.
struct LyapunovSolution {
  Eigen::MatrixXd P;  ///< n x n, symmetrised solution of Aᵀ P + P A = −Q
  double residual = 0.0;           ///< ‖AᵀP + PA + Q‖_F (formed in long double)
  double relative_residual = 0.0;  ///< residual / (2‖A‖_F‖P‖_F + ‖Q‖_F)
  /// ‖X − Xᵀ‖_F / ‖X‖_F of the raw solution X before symmetrisation: the back substitution
  /// computes every block independently, so this measures its rounding error.
  double symmetry_error = 0.0;
  /// sep(Aᵀ, −A) = σ_min(I⊗Aᵀ + Aᵀ⊗I) (exact, 2-norm) or 1/‖Ω⁻¹‖₁ (estimate); 0 if singular.
  double sep = 0.0;
  /// Relative condition number of the problem, first-order bound (Higham, Accuracy and
  /// Stability, §16.2): κ = (‖Q‖ + 2‖A‖‖P‖) / (sep · ‖P‖); an upper bound on SB03QD's estimate.
  double condition = 0.0;
  /// 2-norm condition number of the Kronecker operator (only when computed exactly, else 0).
  double kronecker_condition = 0.0;
  std::string condition_method;  ///< "kronecker-svd" or "1-norm estimate"
  int refinement_steps = 0;      ///< steps actually taken
};

/// Solves Aᵀ P + P A = −Q for P (n x n). A: n x n, any matrix with λ_i + λ_j ≠ 0 for all
/// eigenvalue pairs (Hurwitz A guarantees it); Q: n x n symmetric (to 1e-12 relative). Errors:
/// empty/non-square/mismatched sizes, non-finite entries, asymmetric Q (kInvalidInput); a
/// (numerically) singular operator, λ_i + λ_j ≈ 0 (kNumericalFailure).
Expected<LyapunovSolution> solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                          const LyapunovOptions& options = {});

/// A second, independent method for tests and small problems: the n² x n² Kronecker system
/// (I⊗Aᵀ + Aᵀ⊗I) vec(P) = −vec(Q) solved by full-pivot LU in long double. O(n⁶); n <= 30.
Expected<Eigen::MatrixXd> solve_lyapunov_kronecker(const Eigen::MatrixXd& A,
                                                   const Eigen::MatrixXd& Q);

}  // namespace ermcsi
