#include "francis_schur.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Householder>
#include <Eigen/Jacobi>
#include <algorithm>
#include <cmath>
#include <limits>

// Why not Eigen::RealSchur itself: it applies each 3-element Householder reflector of the
// Francis sweep through generic block expressions (a GEMV and a rank-1 update on 3-row or
// 3-column blocks), which cost about 2.5x the instructions of the arithmetic; at n = 60 the
// sweeps were 14.0 M of its 16.5 M instructions. LAPACK's dlahqr (the same double-shift QR, used
// below n = 75 by every dhseqr) measured slower still (cmake/ermcsiLapack.cmake). The code below
// follows Eigen 3.4's RealSchur::computeFromHessenberg step by step; only the reflector
// applications are written out as loops, which the compiler keeps in registers (and vectorises
// along the columns for the right-hand applications).

namespace ermcsi::francis {
namespace {

using Eigen::Index;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Sweep {
  Eigen::MatrixXd& T;
  Eigen::MatrixXd& U;
  Index size;

  // (I − τ v vᵀ) applied from the left to rows r..r+m−1 (m = 2 or 3), columns c0..size−1;
  // v = (1, e1[, e2]).
  void left(Index r, Index m, Index c0, double tau, double e1, double e2) {
    for (Index j = c0; j < size; ++j) {
      double* col = &T(r, j);
      const double s = tau * (col[0] + e1 * col[1] + (m == 3 ? e2 * col[2] : 0.0));
      col[0] -= s;
      col[1] -= s * e1;
      if (m == 3) col[2] -= s * e2;
    }
  }

  // The same from the right to columns c..c+m−1 of X, rows 0..rows−1.
  static void right(Eigen::MatrixXd& X, Index c, Index m, Index rows, double tau, double e1,
                    double e2) {
    double* x0 = &X(0, c);
    double* x1 = &X(0, c + 1);
    double* x2 = m == 3 ? &X(0, c + 2) : nullptr;
    if (m == 3) {
      for (Index i = 0; i < rows; ++i) {
        const double s = tau * (x0[i] + e1 * x1[i] + e2 * x2[i]);
        x0[i] -= s;
        x1[i] -= s * e1;
        x2[i] -= s * e2;
      }
    } else {
      for (Index i = 0; i < rows; ++i) {
        const double s = tau * (x0[i] + e1 * x1[i]);
        x0[i] -= s;
        x1[i] -= s * e1;
      }
    }
  }

  Index find_small_subdiag(Index iu, double zero) const {
    Index res = iu;
    while (res > 0) {
      double s = std::abs(T(res - 1, res - 1)) + std::abs(T(res, res));
      s = std::max(s * kEps, zero);
      if (std::abs(T(res, res - 1)) <= s) break;
      --res;
    }
    return res;
  }

  // Rows iu−1, iu decouple: a real pair is rotated to upper triangular form, a complex pair
  // stays a 2x2 block.
  void split_off_two_rows(Index iu, double exshift) {
    const double p = 0.5 * (T(iu - 1, iu - 1) - T(iu, iu));
    const double q = p * p + T(iu, iu - 1) * T(iu - 1, iu);
    T(iu, iu) += exshift;
    T(iu - 1, iu - 1) += exshift;
    if (q >= 0.0) {
      const double z = std::sqrt(std::abs(q));
      Eigen::JacobiRotation<double> rot;
      rot.makeGivens(p >= 0.0 ? p + z : p - z, T(iu, iu - 1));
      T.rightCols(size - iu + 1).applyOnTheLeft(iu - 1, iu, rot.adjoint());
      T.topRows(iu + 1).applyOnTheRight(iu - 1, iu, rot);
      T(iu, iu - 1) = 0.0;
      U.applyOnTheRight(iu - 1, iu, rot);
    }
    if (iu > 1) T(iu - 1, iu - 2) = 0.0;
  }

  // Wilkinson's shift, with Eigen's exceptional shifts at iterations 10 and 30.
  void compute_shift(Index iu, Index iter, double& exshift, Eigen::Vector3d& shift) {
    shift << T(iu, iu), T(iu - 1, iu - 1), T(iu, iu - 1) * T(iu - 1, iu);
    if (iter == 10) {
      exshift += shift(0);
      for (Index i = 0; i <= iu; ++i) T(i, i) -= shift(0);
      const double s = std::abs(T(iu, iu - 1)) + std::abs(T(iu - 1, iu - 2));
      shift << 0.75 * s, 0.75 * s, -0.4375 * s * s;
    }
    if (iter == 30) {
      double s = (shift(1) - shift(0)) / 2.0;
      s = s * s + shift(2);
      if (s > 0.0) {
        s = std::sqrt(s);
        if (shift(1) < shift(0)) s = -s;
        s = s + (shift(1) - shift(0)) / 2.0;
        s = shift(0) - shift(2) / s;
        exshift += s;
        for (Index i = 0; i <= iu; ++i) T(i, i) -= s;
        shift.setConstant(0.964);
      }
    }
  }

  // Where the sweep starts (im) and its first reflector vector.
  Index init_step(Index il, Index iu, const Eigen::Vector3d& shift, Eigen::Vector3d& v) const {
    Index im = iu - 2;
    for (; im >= il; --im) {
      const double Tmm = T(im, im), r = shift(0) - Tmm, s = shift(1) - Tmm;
      v(0) = (r * s - shift(2)) / T(im + 1, im) + T(im, im + 1);
      v(1) = T(im + 1, im + 1) - Tmm - r - s;
      v(2) = T(im + 2, im + 1);
      if (im == il) break;
      const double lhs = T(im, im - 1) * (std::abs(v(1)) + std::abs(v(2)));
      const double rhs =
          v(0) * (std::abs(T(im - 1, im - 1)) + std::abs(Tmm) + std::abs(T(im + 1, im + 1)));
      if (std::abs(lhs) < kEps * rhs) break;
    }
    return im;
  }

  void step(Index il, Index im, Index iu, const Eigen::Vector3d& first) {
    for (Index k = im; k <= iu - 2; ++k) {
      const bool first_iteration = k == im;
      Eigen::Vector3d v = first_iteration ? first : Eigen::Vector3d(T.block<3, 1>(k, k - 1));
      double tau = 0.0, beta = 0.0;
      Eigen::Vector2d ess;
      v.makeHouseholder(ess, tau, beta);
      if (beta == 0.0) continue;
      if (first_iteration && k > il)
        T(k, k - 1) = -T(k, k - 1);
      else if (!first_iteration)
        T(k, k - 1) = beta;
      left(k, 3, k, tau, ess(0), ess(1));
      right(T, k, 3, std::min(iu, k + 3) + 1, tau, ess(0), ess(1));
      right(U, k, 3, size, tau, ess(0), ess(1));
    }
    Eigen::Vector2d v = T.block<2, 1>(iu - 1, iu - 2);
    double tau = 0.0, beta = 0.0;
    Eigen::Matrix<double, 1, 1> ess;
    v.makeHouseholder(ess, tau, beta);
    if (beta != 0.0) {
      T(iu - 1, iu - 2) = beta;
      left(iu - 1, 2, iu - 1, tau, ess(0), 0.0);
      right(T, iu - 1, 2, iu + 1, tau, ess(0), 0.0);
      right(U, iu - 1, 2, size, tau, ess(0), 0.0);
    }
    // The reflectors leave rounding-sized entries below the subdiagonal: clear them.
    for (Index i = im + 2; i <= iu; ++i) {
      T(i, i - 2) = 0.0;
      if (i > im + 2) T(i, i - 3) = 0.0;
    }
  }
};

}  // namespace

Status real_schur(const Eigen::MatrixXd& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U,
                  Eigen::HessenbergDecomposition<Eigen::MatrixXd>* hess) {
  const Index n = M.rows();
  const double scale = M.cwiseAbs().maxCoeff();
  if (scale < std::numeric_limits<double>::min()) {
    T->setZero(n, n);
    U->setIdentity(n, n);
    return Status::Ok();
  }
  Eigen::HessenbergDecomposition<Eigen::MatrixXd> local;
  Eigen::HessenbergDecomposition<Eigen::MatrixXd>& h = hess ? *hess : local;
  h.compute(M / scale);
  *U = h.matrixQ();
  *T = h.matrixH();
  Sweep w{*T, *U, n};
  // The L1 norm of the Hessenberg matrix and Eigen's deflation floor (ε² of it).
  double norm = 0.0;
  for (Index j = 0; j < n; ++j) norm += T->col(j).head(std::min(n, j + 2)).cwiseAbs().sum();
  const double zero = std::max(norm * kEps * kEps, std::numeric_limits<double>::min());
  const Index max_iters = 40 * n;
  Index iu = n - 1, iter = 0, total = 0;
  double exshift = 0.0;
  if (norm != 0.0) {
    while (iu >= 0) {
      const Index il = w.find_small_subdiag(iu, zero);
      if (il == iu) {  // one root
        (*T)(iu, iu) += exshift;
        if (iu > 0) (*T)(iu, iu - 1) = 0.0;
        --iu;
        iter = 0;
      } else if (il == iu - 1) {  // two roots
        w.split_off_two_rows(iu, exshift);
        iu -= 2;
        iter = 0;
      } else {
        Eigen::Vector3d first = Eigen::Vector3d::Zero(), shift;
        w.compute_shift(iu, iter, exshift, shift);
        ++iter;
        if (++total > max_iters)
          return numerical_failure(
              "Lyapunov solve: the real Schur decomposition did not converge");
        const Index im = w.init_step(il, iu, shift, first);
        w.step(il, im, iu, first);
      }
    }
  }
  *T *= scale;
  return Status::Ok();
}

}  // namespace ermcsi::francis
