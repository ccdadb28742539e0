// Hooks of the Lyapunov solver for its tests and benchmarks (design stage, private).
#pragma once

#include <Eigen/Core>

#include "ermcsi/core/status.h"
#include "ermcsi/design/lyapunov.h"

namespace ermcsi::detail {

/// solve_lyapunov with the real Schur form always from Eigen's algorithm, even where the build
/// would take it from LAPACK (n >= lyapunov_large_order()): the second method the LAPACK path is
/// tested against. Same errors as solve_lyapunov.
Expected<LyapunovSolution> solve_lyapunov_eigen_schur(const Eigen::MatrixXd& A,
                                                      const Eigen::MatrixXd& Q,
                                                      const LyapunovOptions& options = {});

/// The order from which solve_lyapunov takes its large-order path (and the Schur form from
/// LAPACK, when linked).
int lyapunov_large_order();

/// Where solve_lyapunov takes the real Schur form from at order n: "eigen" (Eigen's algorithm:
/// Eigen::RealSchur below 16, its port with inlined reflectors, francis_schur.h, from 16 on) or
/// "lapack dhseqr" (dgehrd + dorghr + dhseqr: n >= 16 in a build with ERMCSI_WITH_LAPACK=ON).
const char* lyapunov_schur_method(int n);

}  // namespace ermcsi::detail
