// The real Schur form for the Lyapunov solver's larger orders (lyapunov.cpp, n >= 16): Eigen's
// own double-shift Francis QR algorithm with its 3-element reflectors applied in plain loops.
// Private to the design stage.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "ermcsi/core/status.h"

namespace ermcsi::francis {

/// Real Schur form M = U T Uᵀ: T upper quasi-triangular with exact zeros below its 1x1 and 2x2
/// diagonal blocks (2x2 only for complex pairs, as Eigen::RealSchur leaves them), U orthogonal.
/// The same algorithm as Eigen::RealSchur (Hessenberg reduction by Eigen, then the same shifts,
/// deflation test, exceptional shifts and iteration limit, 40 per row), so T and U agree with
/// Eigen's to rounding. M: n x n, finite. Errors: kNumericalFailure when the QR iteration does
/// not converge. hess: the Hessenberg reduction's storage, reused across calls when given (no
/// allocation at an unchanged n).
Status real_schur(const Eigen::MatrixXd& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U,
                  Eigen::HessenbergDecomposition<Eigen::MatrixXd>* hess = nullptr);

}  // namespace ermcsi::francis
