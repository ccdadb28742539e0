// Seeded test matrices for the Lyapunov solver's tests: Hurwitz A of two kinds and SPD Q.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <random>

namespace ermcsi_test {

/// Hurwitz A = W Λ W⁻¹ with Λ block diagonal: complex pairs −a ± bi (2x2 Schur blocks), a, b in
/// [0.2, 3], and for odd n one real eigenvalue; W orthogonal times a mild diagonal scaling, so A is
/// non-normal with a moderate condition.
inline Eigen::MatrixXd hurwitz_pairs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.2, 3.0);
  Eigen::MatrixXd M(n, n), L = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng);
  const Eigen::MatrixXd V = Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
  for (int i = 0; i < n; i += 2) {
    if (i + 1 < n) {
      const double a = u(rng), b = u(rng);
      L(i, i) = L(i + 1, i + 1) = -a;
      L(i, i + 1) = b;
      L(i + 1, i) = -b;
    } else {
      L(i, i) = -u(rng);
    }
  }
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s(i) = 1.0 + 0.5 * i / n;
  const Eigen::MatrixXd W = V * s.asDiagonal();
  return W * L * W.inverse();
}

/// Dense Gaussian A (spectral radius about 1) shifted by −2 into the left half plane, with mixed
/// real and complex eigenvalues, as bench_lyapunov's 60x60 case.
inline Eigen::MatrixXd hurwitz_dense(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng) / std::sqrt(double(n));
  return M - 2.0 * Eigen::MatrixXd::Identity(n, n);
}

/// Symmetric positive definite M Mᵀ + n I from a Gaussian M.
inline Eigen::MatrixXd random_spd(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng);
  return M * M.transpose() + n * Eigen::MatrixXd::Identity(n, n);
}

}  // namespace ermcsi_test
