// The real Schur form from LAPACK, for the Lyapunov solver's larger orders (lyapunov.cpp).
// Private to the design stage; compiled only when configure found LAPACK (ERMCSI_HAVE_LAPACK,
// cmake/ermcsiLapack.cmake).
#pragma once

#include <Eigen/Core>

#include "ermcsi/core/status.h"

namespace ermcsi::lapack {

/// True when the build links LAPACK (otherwise real_schur always fails).
bool available();

/// Real Schur form M = U T Uᵀ (T upper quasi-triangular in LAPACK's standard form: 2x2 diagonal
/// blocks only for complex pairs, exact zeros below them and below the 1x1 blocks), from
/// dgehrd + dorghr + dhseqr. M: n x n, finite. Errors: kNumericalFailure when the QR iteration
/// does not converge (dhseqr INFO > 0) or LAPACK is not linked.
Status real_schur(const Eigen::MatrixXd& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U);

}  // namespace ermcsi::lapack
