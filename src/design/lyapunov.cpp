#include "ermcsi/design/lyapunov.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <complex>
#include <limits>
#include <memory>
#include <type_traits>
#include <sstream>
#include <vector>

#include "ermcsi/core/checks.h"
#include "francis_schur.h"
#include "lapack_schur.h"
#include "lyapunov_internal.h"

namespace ermcsi {
namespace {

using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The solver is written once for two storage kinds: Eigen::Dynamic (heap, any n) and a fixed
// upper bound on n (kSmallOrder), whose matrices live on the stack. The small kind makes the
// 4x4 paper solve allocation-free; both run the same arithmetic in the same order.
constexpr int kSmallOrder = 8;

// From this order on, the heap path solves only one triangle of the symmetric equation (the
// symmetric half solves of Kernel, SLICOT SB03MY's scheme), estimates the condition on the
// operator restricted to symmetric matrices (SB03QY's), forms the long-double residual each
// refinement step solves against with the dot kernel below instead of Eigen's long-double
// products (the residual reported after the last step is updated from it exactly, see
// refine_update_with_residual, or recomputed when its bound is loose), and takes the real Schur
// form from LAPACK when the build was configured with ERMCSI_WITH_LAPACK=ON. Below 16 nothing
// changes, so the paper's 4x4 design and the shipped robots' 12- and 14-state designs stay
// bit-identical.
// LAPACK is off by default because it is not faster here: Schur form alone, -O3, one process,
// n = 16 / 60 / 100: Eigen's RealSchur 30 µs / 0.85 ms / 4.9 ms, dgehrd + dorghr + dhseqr with
// reference LAPACK 3.11 34 µs / 1.33 ms / 6.2 ms, with ATLAS 52 µs / 1.07 ms / 5.3 ms (OpenBLAS
// 0.3.21 about Eigen's speed); all run the same double-shift QR (dlahqr below n = 75). The
// default large path now takes the form from francis_schur.cpp (Eigen's algorithm with the
// reflectors inlined: 8.9 M instructions at n = 60 against RealSchur's 16.5 M), faster still.
constexpr int kLargeOrder = 16;

// AᵀP + PA + Q in long double for a symmetric P, rounded once, into R: PA = (AᵀP)ᵀ, so
// R_ij = R_ji = Q_ij + S_ij + S_ji with S = AᵀP, both dots of a pair formed together (no
// long-double matrix is stored, and R is exactly symmetric). Eigen's long-double product kernel
// keeps more accumulators than the x87 stack holds and spills (measured 0.74 ms for one 60x60
// product, 25x its double kernel); the loop below keeps four accumulators.
void residual_long_dots_symmetric(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P,
                                  const Eigen::MatrixXd& Q, Eigen::MatrixXd* R) {
  const int n = static_cast<int>(A.rows());
  R->resize(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      const double *ai = &A(0, i), *pj = &P(0, j), *aj = &A(0, j), *pi = &P(0, i);
      long double s0 = 0.0L, s1 = 0.0L, t0 = 0.0L, t1 = 0.0L;
      int k = 0;
      for (; k + 1 < n; k += 2) {
        s0 += static_cast<long double>(ai[k]) * pj[k];
        t0 += static_cast<long double>(aj[k]) * pi[k];
        s1 += static_cast<long double>(ai[k + 1]) * pj[k + 1];
        t1 += static_cast<long double>(aj[k + 1]) * pi[k + 1];
      }
      if (k < n) {
        s0 += static_cast<long double>(ai[k]) * pj[k];
        t0 += static_cast<long double>(aj[k]) * pi[k];
      }
      (*R)(i, j) = (*R)(j, i) = static_cast<double>(Q(i, j) + ((s0 + s1) + (t0 + t1)));
    }
}

// The last refinement step's update X⁺ = fl(X + D), D = (dX + dXᵀ)/2 (the same X⁺ as
// X += D), with R taken from R(X) = AᵀX + XA + Q (the long-double residual the step solved
// against, rounded once) to R(X⁺) without a second long-double pass. TwoSum (Knuth) gives each
// sum's rounding error δ exactly, X⁺ = X + D − δ, so R(X⁺) = R(X) + L(E) with L(E) = AᵀE + EA
// and E = D − δ. E is the refinement correction, near u‖X‖·cond, so L(E) formed in double (one
// blocked Eigen product, ~25 µs at n = 60 against ~125 µs for the x87 pass) is off by about
// 2(n + 3)u‖A‖‖E‖, far below the residual of X⁺ itself (about u‖A‖‖X‖). Returns that bound plus
// the rounding of R(X), 2u‖R(X)‖ (Frobenius), so the caller can fall back to the long-double
// pass when the shortcut is not accurate enough. dX is consumed (its storage then holds AᵀE),
// E is a workspace; R stays exactly symmetric.
double refine_update_with_residual(const Eigen::MatrixXd& A, Eigen::MatrixXd* dX,
                                   Eigen::MatrixXd* X, Eigen::MatrixXd* R, Eigen::MatrixXd* E) {
  const int n = static_cast<int>(A.rows());
  E->resize(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      const double x = (*X)(i, j), d = 0.5 * ((*dX)(i, j) + (*dX)(j, i));
      const double xn = x + d, z = xn - x;
      const double delta = (x - (xn - z)) + (d - z);
      (*X)(i, j) = (*X)(j, i) = xn;
      (*E)(i, j) = (*E)(j, i) = d - delta;
    }
  const double u = std::numeric_limits<double>::epsilon() / 2.0;
  const double bound = 2.0 * (n + 3) * u * A.norm() * E->norm() + 2.0 * u * R->norm();
  Eigen::MatrixXd& S = *dX;
  S.noalias() = A.transpose() * (*E);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) (*R)(i, j) = (*R)(j, i) = (*R)(i, j) + (S(i, j) + S(j, i));
  return bound;
}

template <int MaxN>
struct Kernel {
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic, 0, MaxN, MaxN>;
  // Block starts plus the end sentinel: n + 1 entries.
  using Blocks = Eigen::Matrix<int, Eigen::Dynamic, 1, 0,
                               MaxN == Eigen::Dynamic ? Eigen::Dynamic : MaxN + 1, 1>;

  // Real Schur factors M = U T Uᵀ, the diagonal block structure of T (start of each 1x1 or
  // 2x2 block), and the scale of T for the singularity test.
  Mat U, T;
  Blocks start;
  int blocks = 0;
  double scale = 0.0;
  Mat Y, Z;  // workspace of solve(): allocated once per solve_lyapunov call, reused
  // n >= kLargeOrder: the symmetric half solves below, which read rows of T as columns of Tt.
  bool large = false;
  Mat Tt;
  // The large path's workspaces (solve_large, estimate_inverse_norm1_symmetric) and, with
  // heap storage, the Hessenberg reduction's: kept with the factors so that a cached Kernel
  // reuses them.
  Mat wX, wdX, wR, wQ, wS, ex, ey, ez;
  std::conditional_t<MaxN == Eigen::Dynamic, Eigen::HessenbergDecomposition<Eigen::MatrixXd>, char>
      hess{};

  // large_order: n >= kLargeOrder (the symmetric half solves); use_lapack: the Schur form from
  // LAPACK when linked. The rest is the same.
  Status factor(const Eigen::MatrixXd& A, bool large_order, bool use_lapack) {
    large = large_order;
    if constexpr (MaxN == Eigen::Dynamic) {
      if (use_lapack && lapack::available()) {
        ERMCSI_RETURN_IF_ERROR(lapack::real_schur(A, &T, &U));
        return index_blocks();
      }
      if (large_order) {  // Eigen's algorithm with the reflectors inlined, francis_schur.h
        ERMCSI_RETURN_IF_ERROR(francis::real_schur(A, &T, &U, &hess));
        return index_blocks();
      }
    }
    const Mat Am = A;
    Eigen::RealSchur<Mat> schur(Am);
    if (schur.info() != Eigen::Success)
      return numerical_failure("Lyapunov solve: the real Schur decomposition did not converge");
    U = schur.matrixU();
    T = schur.matrixT();
    return index_blocks();
  }

  Status index_blocks() {
    const int n = static_cast<int>(T.rows());
    start.resize(n + 1);
    blocks = 0;
    // Eigen and LAPACK write exact zeros below the diagonal between blocks, so a non-zero
    // subdiagonal entry marks a 2x2 block of a complex pair.
    for (int i = 0; i < n; i += (i + 1 < n && T(i + 1, i) != 0.0) ? 2 : 1) start(blocks++) = i;
    start(blocks) = n;
    scale = std::max(T.cwiseAbs().maxCoeff(), std::numeric_limits<double>::min());
    Y.resize(n, n);
    Z.resize(n, n);
    if (!large) return Status::Ok();
    Tt = T.transpose();
    return factor_pairs();
  }

  // The large path's block systems, factored once: every half solve and the estimator visit
  // the same (k, l) pairs, and the pq x pq system of block_solve (up to 4x4, built and
  // eliminated on each visit) cost about 700 instructions a pair. The adjoint's system is the
  // transpose (I⊗Tkk + Tll⊗I = (I⊗Tkkᵀ + Tllᵀ⊗I)ᵀ), solved with the same factors.
  struct PairLU {
    double lu[4][4];  // P K = L U, L unit lower (below the diagonal), U upper
    int swap[4];      // row c was swapped with row swap[c] at step c
    int pq;
  };
  std::vector<PairLU> pairs;  // pair (bk <= bl) at bl (bl + 1) / 2 + bk

  Status factor_pairs() {
    pairs.resize(static_cast<std::size_t>(blocks) * (blocks + 1) / 2);
    for (int bl = 0; bl < blocks; ++bl) {
      const int l0 = start(bl), q = start(bl + 1) - l0;
      for (int bk = 0; bk <= bl; ++bk) {
        const int k0 = start(bk), p = start(bk + 1) - k0;
        PairLU& f = pairs[static_cast<std::size_t>(bl) * (bl + 1) / 2 + bk];
        f.pq = p * q;
        auto& K = f.lu;
        for (int r = 0; r < f.pq; ++r)
          for (int c = 0; c < f.pq; ++c) K[r][c] = 0.0;
        for (int c = 0; c < q; ++c)
          for (int i = 0; i < p; ++i)
            for (int j = 0; j < p; ++j) K[c * p + i][c * p + j] += T(k0 + j, k0 + i);
        for (int r = 0; r < q; ++r)
          for (int c = 0; c < q; ++c)
            for (int i = 0; i < p; ++i) K[r * p + i][c * p + i] += T(l0 + c, l0 + r);
        // Partial pivoting; the smallest pivot is block_solve's singularity test.
        for (int c = 0; c < f.pq; ++c) {
          int piv = c;
          for (int r = c + 1; r < f.pq; ++r)
            if (std::abs(K[r][c]) > std::abs(K[piv][c])) piv = r;
          f.swap[c] = piv;
          if (piv != c)
            for (int j = 0; j < f.pq; ++j) std::swap(K[c][j], K[piv][j]);
          if (!(std::abs(K[c][c]) > 4.0 * kEps * scale)) return singular(std::abs(K[c][c]));
          for (int r = c + 1; r < f.pq; ++r) {
            K[r][c] /= K[c][c];
            for (int j = c + 1; j < f.pq; ++j) K[r][j] -= K[r][c] * K[c][j];
          }
        }
      }
    }
    return Status::Ok();
  }

  // block_solve for pair (bk <= bl) from its factors: K w = r, or Kᵀ w = r for the adjoint.
  void pair_solve(int bk, int bl, const double* R, double* W, bool adjoint) const {
    const PairLU& f = pairs[static_cast<std::size_t>(bl) * (bl + 1) / 2 + bk];
    const auto& K = f.lu;
    const int m = f.pq;
    if (m == 1) {
      W[0] = R[0] / K[0][0];
      return;
    }
    double b[4];
    for (int i = 0; i < m; ++i) b[i] = R[i];
    if (!adjoint) {  // L U w = P r
      for (int c = 0; c < m; ++c) std::swap(b[c], b[f.swap[c]]);
      for (int i = 1; i < m; ++i)
        for (int j = 0; j < i; ++j) b[i] -= K[i][j] * b[j];
      for (int i = m - 1; i >= 0; --i) {
        for (int j = i + 1; j < m; ++j) b[i] -= K[i][j] * b[j];
        b[i] /= K[i][i];
      }
    } else {  // Uᵀ Lᵀ (P w) = r
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < i; ++j) b[i] -= K[j][i] * b[j];
        b[i] /= K[i][i];
      }
      for (int i = m - 2; i >= 0; --i)
        for (int j = i + 1; j < m; ++j) b[i] -= K[j][i] * b[j];
      for (int c = m - 1; c >= 0; --c) std::swap(b[c], b[f.swap[c]]);
    }
    for (int i = 0; i < m; ++i) W[i] = b[i];
  }

  // λ(M) from the diagonal blocks of T, with Eigen::EigenSolver's formula for a 2x2 block
  // [a b; c d] (complex pair (a + d)/2 ± i·sqrt(−((a − d)²/4 + bc)), scaled against overflow).
  Eigen::VectorXcd eigenvalues() const {
    Eigen::VectorXcd ev(T.rows());
    for (int b = 0; b < blocks; ++b) {
      const int i = start(b);
      if (start(b + 1) - i == 1) {
        ev(i) = T(i, i);
        continue;
      }
      const double p = 0.5 * (T(i, i) - T(i + 1, i + 1));
      const double maxval = std::max(std::abs(p), std::max(std::abs(T(i + 1, i)), std::abs(T(i, i + 1))));
      const double t0 = T(i + 1, i) / maxval, t1 = T(i, i + 1) / maxval, p0 = p / maxval;
      const double z = maxval * std::sqrt(std::abs(p0 * p0 + t0 * t1));
      ev(i) = std::complex<double>(T(i + 1, i + 1) + p, z);
      ev(i + 1) = std::complex<double>(T(i + 1, i + 1) + p, -z);
    }
    return ev;
  }

  // Tkkᵀ W + W Tll = R (adjoint false) or Tkk W + W Tllᵀ = R (adjoint true) for one p x q block,
  // p, q <= 2, written into W. 1x1 blocks (real eigenvalues) divide; the others solve the
  // (pq) x (pq) Kronecker system on the stack: vec(TkkᵀW) = (I_q ⊗ Tkkᵀ) vec W,
  // vec(W Tll) = (Tllᵀ ⊗ I_p) vec W (and likewise with Tkk, Tllᵀ for the adjoint).
  Status block_solve(int k0, int p, int l0, int q, const double* R, double* W, bool adjoint) const {
    if (p == 1 && q == 1) {
      const double d = T(k0, k0) + T(l0, l0);
      if (!(std::abs(d) > 4.0 * kEps * scale)) return singular(std::abs(d));
      W[0] = R[0] / d;
      return Status::Ok();
    }
    const int pq = p * q;
    double K[4][4] = {}, b[4];
    for (int c = 0; c < q; ++c)
      for (int i = 0; i < p; ++i)
        for (int j = 0; j < p; ++j)
          K[c * p + i][c * p + j] += adjoint ? T(k0 + i, k0 + j) : T(k0 + j, k0 + i);
    for (int r = 0; r < q; ++r)
      for (int c = 0; c < q; ++c)
        for (int i = 0; i < p; ++i)
          K[r * p + i][c * p + i] += adjoint ? T(l0 + r, l0 + c) : T(l0 + c, l0 + r);
    for (int i = 0; i < pq; ++i) b[i] = R[i];
    // Gaussian elimination with partial pivoting on the (at most 4x4) system; the smallest
    // pivot is the singularity test, as for the 1x1 blocks.
    double min_pivot = std::numeric_limits<double>::infinity();
    for (int c = 0; c < pq; ++c) {
      int piv = c;
      for (int r = c + 1; r < pq; ++r)
        if (std::abs(K[r][c]) > std::abs(K[piv][c])) piv = r;
      if (piv != c) {
        for (int j = c; j < pq; ++j) std::swap(K[c][j], K[piv][j]);
        std::swap(b[c], b[piv]);
      }
      min_pivot = std::min(min_pivot, std::abs(K[c][c]));
      if (!(min_pivot > 4.0 * kEps * scale)) return singular(min_pivot);
      for (int r = c + 1; r < pq; ++r) {
        const double f = K[r][c] / K[c][c];
        for (int j = c + 1; j < pq; ++j) K[r][j] -= f * K[c][j];
        b[r] -= f * b[c];
      }
    }
    for (int i = pq - 1; i >= 0; --i) {
      double v = b[i];
      for (int j = i + 1; j < pq; ++j) v -= K[i][j] * W[j];
      W[i] = v / K[i][i];
    }
    return Status::Ok();
  }

  Status singular(double pivot) const {
    return numerical_failure(fmt::format(
        "Lyapunov solve: the operator AᵀX + XA is singular to working precision (an "
        "eigenvalue pair with λ_i + λ_j ≈ 0, pivot {:.3g} vs ‖T‖ {:.3g})",
        pivot, scale));
  }

  // In Schur coordinates, Tᵀ Z + Z T = Y for Z (Y is overwritten by Z): block by block in
  // increasing (k, l) order, because Tᵀ is block lower and T block upper triangular. The two
  // update sums run sequentially over contiguous columns of T; no allocation.
  Status triangular(Mat& Yz) const {
    double R[4], W[4];
    for (int bk = 0; bk < blocks; ++bk) {
      const int k0 = start(bk), p = start(bk + 1) - k0;
      for (int bl = 0; bl < blocks; ++bl) {
        const int l0 = start(bl), q = start(bl + 1) - l0;
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) {
            double r = Yz(k0 + i, l0 + j);
            const double* t = &T(0, k0 + i);
            const double* z = &Yz(0, l0 + j);
            double s = 0.0;
            for (int a = 0; a < k0; ++a) s = a == 0 ? t[0] * z[0] : s + t[a] * z[a];
            if (k0 > 0) r -= s;
            const double* u = &T(0, l0 + j);
            s = 0.0;
            for (int b = 0; b < l0; ++b) s = b == 0 ? Yz(k0 + i, 0) * u[0] : s + Yz(k0 + i, b) * u[b];
            if (l0 > 0) r -= s;
            R[j * p + i] = r;
          }
        ERMCSI_RETURN_IF_ERROR(block_solve(k0, p, l0, q, R, W, false));
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) Yz(k0 + i, l0 + j) = W[j * p + i];
      }
    }
    return Status::Ok();
  }

  // The adjoint in Schur coordinates, T W + W Tᵀ = G (G overwritten by W): T is block upper
  // triangular on the left and Tᵀ block lower on the right, so blocks go in decreasing (k, l).
  Status triangular_adjoint(Mat& Gw) const {
    const int n = static_cast<int>(T.rows());
    double R[4], W[4];
    for (int bk = blocks - 1; bk >= 0; --bk) {
      const int k0 = start(bk), p = start(bk + 1) - k0;
      for (int bl = blocks - 1; bl >= 0; --bl) {
        const int l0 = start(bl), q = start(bl + 1) - l0;
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) {
            double r = Gw(k0 + i, l0 + j);
            for (int a = k0 + p; a < n; ++a) r -= T(k0 + i, a) * Gw(a, l0 + j);
            for (int b = l0 + q; b < n; ++b) r -= Gw(k0 + i, b) * T(l0 + j, b);
            R[j * p + i] = r;
          }
        ERMCSI_RETURN_IF_ERROR(block_solve(k0, p, l0, q, R, W, true));
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) Gw(k0 + i, l0 + j) = W[j * p + i];
      }
    }
    return Status::Ok();
  }

  // The symmetric half solves of the large path (SLICOT SB03MY's scheme): for a symmetric
  // right-hand side the solution is symmetric, so only the blocks on and above the block
  // diagonal are solved (half the work of triangular()) and each is mirrored below it at once.
  // The mirror makes every update sum a dot product of two contiguous columns: a row of Z is a
  // column of Z, a row of T a column of Tt. Only the upper triangle of the input is read (the
  // lower one is overwritten by the mirror); on return the whole matrix holds the solution.
  static double dot(const double* x, const double* y, int len) {
    if (len <= 0) return 0.0;
    return Eigen::Map<const Eigen::VectorXd>(x, len).dot(Eigen::Map<const Eigen::VectorXd>(y, len));
  }

  // Writes the solved p x q block W at (k0, l0) and its mirror at (l0, k0). A diagonal block
  // (k0 == l0) was solved from a symmetric right-hand side; its two off-diagonal entries agree
  // to rounding and are averaged, so that the stored Z is exactly symmetric.
  static void store_mirrored(Mat& Z, int k0, int p, int l0, int q, double* W) {
    if (k0 == l0 && p == 2) W[1] = W[2] = 0.5 * (W[1] + W[2]);
    for (int j = 0; j < q; ++j)
      for (int i = 0; i < p; ++i) Z(k0 + i, l0 + j) = Z(l0 + j, k0 + i) = W[j * p + i];
  }

  // Tᵀ Z + Z T = Y for symmetric Y (Y overwritten by Z): columns of blocks l in increasing
  // order, blocks k <= l of each in increasing order, as triangular() restricted to k <= l.
  Status triangular_symmetric(Mat& Z) const {
    const int n = static_cast<int>(T.rows());
    const double* t = T.data();
    const double* z = Z.data();
    double R[4], W[4];
    for (int bl = 0; bl < blocks; ++bl) {
      const int l0 = start(bl), q = start(bl + 1) - l0;
      for (int bk = 0; bk <= bl; ++bk) {
        const int k0 = start(bk), p = start(bk + 1) - k0;
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) {
            const int row = k0 + i, col = l0 + j;
            // Z(a, col), a < k0: this column, done; Z(row, b) = Z(b, row), b < l0: mirrored.
            R[j * p + i] = Z(std::min(row, col), std::max(row, col)) -
                           dot(t + std::ptrdiff_t(row) * n, z + std::ptrdiff_t(col) * n, k0) -
                           dot(z + std::ptrdiff_t(row) * n, t + std::ptrdiff_t(col) * n, l0);
          }
        pair_solve(bk, bl, R, W, false);
        store_mirrored(Z, k0, p, l0, q, W);
      }
    }
    return Status::Ok();
  }

  // T W + W Tᵀ = G for symmetric G (G overwritten by W): the adjoint of triangular_symmetric,
  // blocks in decreasing order, k <= l.
  Status triangular_adjoint_symmetric(Mat& G) const {
    const int n = static_cast<int>(T.rows());
    const double* tt = Tt.data();
    const double* g = G.data();
    double R[4], W[4];
    for (int bl = blocks - 1; bl >= 0; --bl) {
      const int l0 = start(bl), q = start(bl + 1) - l0;
      for (int bk = bl; bk >= 0; --bk) {
        const int k0 = start(bk), p = start(bk + 1) - k0;
        const int a0 = k0 + p, b0 = l0 + q;
        for (int j = 0; j < q; ++j)
          for (int i = 0; i < p; ++i) {
            const int row = k0 + i, col = l0 + j;
            // Σ_{a >= a0} T(row, a) W(a, col) + Σ_{b >= b0} W(row, b) T(col, b), with
            // T(r, a) = Tt(a, r) and W(row, b) = W(b, row) (mirrored).
            R[j * p + i] =
                G(std::min(row, col), std::max(row, col)) -
                dot(tt + std::ptrdiff_t(row) * n + a0, g + std::ptrdiff_t(col) * n + a0, n - a0) -
                dot(g + std::ptrdiff_t(row) * n + b0, tt + std::ptrdiff_t(col) * n + b0, n - b0);
          }
        pair_solve(bk, bl, R, W, true);
        store_mirrored(G, k0, p, l0, q, W);
      }
    }
    return Status::Ok();
  }

  // Mᵀ X + X M = F for a symmetric F with the half solve: X is symmetric up to the rounding of
  // the back transformation U Z Uᵀ (Z itself is exactly symmetric).
  Status solve_symmetric(const Mat& F, Mat* X) {
    Z.noalias() = U.transpose() * F;
    Y.noalias() = Z * U;
    ERMCSI_RETURN_IF_ERROR(triangular_symmetric(Y));
    Z.noalias() = U * Y;
    X->noalias() = Z * U.transpose();
    return Status::Ok();
  }

  // Mᵀ X + X M = F for a general F (M = U T Uᵀ): Z = Uᵀ X U solves Tᵀ Z + Z T = Uᵀ F U.
  Status solve(const Mat& F, Mat* X) {
    Z.noalias() = U.transpose() * F;
    Y.noalias() = Z * U;
    ERMCSI_RETURN_IF_ERROR(triangular(Y));
    Z.noalias() = U * Y;
    X->noalias() = Z * U.transpose();
    return Status::Ok();
  }

  // AᵀX + XA + Q in long double, so that refinement sees the true rounding of X.
  static Mat residual_long(const Mat& A, const Mat& X, const Mat& Q) {
    const LMat Al = A.template cast<long double>(), Xl = X.template cast<long double>();
    const LMat R = Al.transpose() * Xl + Xl * Al + Q.template cast<long double>();
    return R.template cast<double>();
  }

  // The same for a symmetric P: PA = (AᵀP)ᵀ, so one product instead of two.
  static Mat residual_long_symmetric(const Mat& A, const Mat& P, const Mat& Q) {
    const LMat S = A.template cast<long double>().transpose() * P.template cast<long double>();
    const LMat R = S + S.transpose() + Q.template cast<long double>();
    return R.template cast<double>();
  }

  // Hager/Higham estimate of ‖Ω_T⁻¹‖₁ for the operator in Schur coordinates, Ω_T(Z) = TᵀZ + ZT
  // (LAPACK DLACON scheme plus Higham's alternating-sign test vector), as SLICOT SB03QY does:
  // Ω = (U⊗U) Ω_T (U⊗U)ᵀ has the same singular values, so the 1-norms of Ω⁻¹ and Ω_T⁻¹ are
  // both within a factor n of ‖Ω⁻¹‖₂ = 1/sep, and no back transformation is needed. Ω_T⁻ᵀ is
  // the adjoint solve T W + W Tᵀ = ·, with the same factors.
  Expected<double> estimate_inverse_norm1() {
    const int n = static_cast<int>(T.rows());
    const int N = n * n;
    Mat x = Mat::Constant(n, n, 1.0 / N), y(n, n), z(n, n);
    double estimate = 0.0;
    int last_j = -1;
    for (int iter = 0; iter < 5; ++iter) {
      y = x;
      ERMCSI_RETURN_IF_ERROR(triangular(y));
      estimate = std::max(estimate, y.cwiseAbs().sum());
      z = y.unaryExpr([](double v) { return v >= 0.0 ? 1.0 : -1.0; });
      ERMCSI_RETURN_IF_ERROR(triangular_adjoint(z));
      Eigen::Index r = 0, c = 0;
      const double zmax = z.cwiseAbs().maxCoeff(&r, &c);
      const int j = static_cast<int>(c * n + r);
      if (iter > 0 && (zmax <= (z.cwiseProduct(x)).sum() || j == last_j)) break;
      last_j = j;
      x.setZero();
      x(r, c) = 1.0;
    }
    for (int idx = 0; idx < N; ++idx)
      y(idx % n, idx / n) =
          (idx % 2 == 0 ? 1.0 : -1.0) * (1.0 + (N > 1 ? double(idx) / (N - 1) : 0.0));
    ERMCSI_RETURN_IF_ERROR(triangular(y));
    return std::max(estimate, 2.0 * y.cwiseAbs().sum() / (3.0 * N));
  }

  // The same estimate for the operator restricted to symmetric matrices, Ω_T,sym⁻¹ (SLICOT
  // SB03QY's choice), with the half solves: every right-hand side of the problem (Q, the
  // residual, AᵀΔP-type perturbations ΔAᵀP + PΔA) is symmetric, so this is the norm that bounds
  // the error of P, and ‖Ω_sym⁻¹‖ <= ‖Ω⁻¹‖. The Hager iteration runs on the unit ball of
  // Σ_ij |X_ij| over symmetric X, whose vertices are ±E_ii and ±(E_ij + E_ji)/2; the gradient
  // sign(Y) of a symmetric Y is symmetric, and the adjoint maps it to a symmetric W.
  Expected<double> estimate_inverse_norm1_symmetric() {
    const int n = static_cast<int>(T.rows());
    Mat &x = ex, &y = ey, &z = ez;
    x.setConstant(n, n, 1.0 / (double(n) * n));
    y.resize(n, n);
    z.resize(n, n);
    double estimate = 0.0;
    Eigen::Index last_r = -1, last_c = -1;
    for (int iter = 0; iter < 5; ++iter) {
      y = x;
      ERMCSI_RETURN_IF_ERROR(triangular_symmetric(y));
      estimate = std::max(estimate, y.cwiseAbs().sum());
      z = y.unaryExpr([](double v) { return v >= 0.0 ? 1.0 : -1.0; });
      ERMCSI_RETURN_IF_ERROR(triangular_adjoint_symmetric(z));
      Eigen::Index r = 0, c = 0;
      const double zmax = z.cwiseAbs().maxCoeff(&r, &c);
      if (r > c) std::swap(r, c);  // the same vertex either way
      if (iter > 0 && (zmax <= (z.cwiseProduct(x)).sum() || (r == last_r && c == last_c))) break;
      last_r = r;
      last_c = c;
      x.setZero();
      x(r, c) = x(c, r) = r == c ? 1.0 : 0.5;
    }
    // Higham's alternating test vector, on the upper triangle (m = 0 .. M − 1) and mirrored;
    // ‖Ω⁻¹x‖₁ / ‖x‖₁ bounds the norm from below like every iterate.
    const double M = 0.5 * n * (n + 1.0);
    int m = 0;
    for (int c = 0; c < n; ++c)
      for (int r = 0; r <= c; ++r, ++m)
        y(r, c) = y(c, r) = (m % 2 == 0 ? 1.0 : -1.0) * (1.0 + (M > 1 ? m / (M - 1) : 0.0));
    const double ynorm = y.cwiseAbs().sum();
    ERMCSI_RETURN_IF_ERROR(triangular_symmetric(y));
    return std::max(estimate, y.cwiseAbs().sum() / ynorm);
  }
};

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

namespace {

// sep and the Kronecker condition from the SVD of the n² x n² operator; returns ‖Ω⁻¹‖₂.
double condition_exact(const Eigen::MatrixXd& A, LyapunovSolution* s) {
  Eigen::BDCSVD<Eigen::MatrixXd> svd(kronecker_operator(A));
  const Eigen::VectorXd sv = svd.singularValues();
  s->sep = sv(sv.size() - 1);
  s->kronecker_condition =
      s->sep > 0.0 ? sv(0) / s->sep : std::numeric_limits<double>::infinity();
  s->condition_method = "kronecker-svd";
  return s->sep > 0.0 ? 1.0 / s->sep : std::numeric_limits<double>::infinity();
}

// The relative residual ‖R‖_F/(2‖A‖_F‖P‖_F + ‖Q‖_F) and the condition
// ‖Ω⁻¹‖·(2‖A‖‖P‖ + ‖Q‖)/‖P‖ of a finished solve (s->residual set), with ‖Ω⁻¹‖ exact up to
// kronecker_max_order and from `estimate` (an Expected<double> of ‖Ω⁻¹‖₁) above it. The norms
// come from the caller, each path computing them on its own storage kind.
template <typename Estimate>
Status set_conditioning(const Eigen::MatrixXd& A, double a_norm, double p_norm, double q_norm,
                        const LyapunovOptions& options, Estimate&& estimate,
                        LyapunovSolution* s) {
  const double denom = 2.0 * a_norm * p_norm + q_norm;
  s->relative_residual = denom > 0.0 ? s->residual / denom : 0.0;
  double inverse_norm = 0.0;
  if (A.rows() <= options.kronecker_max_order) {
    inverse_norm = condition_exact(A, s);
  } else {
    auto est = estimate();
    if (!est) return est.error();
    inverse_norm = *est;
    s->sep = inverse_norm > 0.0 ? 1.0 / inverse_norm : 0.0;
    s->condition_method = "1-norm estimate";
  }
  s->condition = p_norm > 0.0 ? inverse_norm * denom / p_norm : inverse_norm * 2.0 * a_norm;
  return Status::Ok();
}

// Orders below kLargeOrder: the full equation, with the small (stack) or heap storage.
template <int MaxN>
Expected<LyapunovSolution> solve_lyapunov_in(const Eigen::MatrixXd& A_in,
                                             const Eigen::MatrixXd& Q_in,
                                             const LyapunovOptions& options) {
  using K = Kernel<MaxN>;
  using Mat = typename K::Mat;
  const int n = static_cast<int>(A_in.rows());
  const Mat A = A_in;
  const Mat Qs = 0.5 * (Q_in + Q_in.transpose());

  K k;
  ERMCSI_RETURN_IF_ERROR(k.factor(A_in, false, false));
  Mat X(n, n), dX(n, n);
  ERMCSI_RETURN_IF_ERROR(k.solve(-Qs, &X));
  LyapunovSolution s;
  for (int step = 0; step < options.refinement_steps; ++step) {
    ERMCSI_RETURN_IF_ERROR(k.solve(-K::residual_long(A, X, Qs), &dX));
    X += dX;
    s.refinement_steps = step + 1;
  }
  const double xnorm = X.norm();
  s.symmetry_error = xnorm > 0.0 ? (X - X.transpose()).norm() / xnorm : 0.0;
  const Mat P = 0.5 * (X + X.transpose());
  s.P = P;
  s.residual = K::residual_long_symmetric(A, P, Qs).norm();
  ERMCSI_RETURN_IF_ERROR(set_conditioning(A_in, A.norm(), P.norm(), Qs.norm(), options,
                                          [&k] { return k.estimate_inverse_norm1(); }, &s));
  return s;
}

// Up to this order the large path keeps its factors and workspaces per thread between calls
// (about 1 MB at n = 128): allocating and freeing them on every call made glibc return the heap
// top to the kernel and fault it back in on the next call, 0.6 ms of a 2.1 ms 60x60 solve.
constexpr int kCachedOrder = 128;

// Orders from kLargeOrder on: the symmetric half solves on heap storage (see Kernel).
Expected<LyapunovSolution> solve_large(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                       const LyapunovOptions& options, bool lapack_schur,
                                       Eigen::VectorXcd* eigenvalues) {
  using K = Kernel<Eigen::Dynamic>;
  const int n = static_cast<int>(A.rows());
  std::unique_ptr<K> owned;
  K* kp = nullptr;
  if (n <= kCachedOrder) {
    thread_local K cached;
    kp = &cached;
  } else {
    owned = std::make_unique<K>();
    kp = owned.get();
  }
  K& k = *kp;
  ERMCSI_RETURN_IF_ERROR(k.factor(A, true, lapack_schur));
  if (eigenvalues) *eigenvalues = k.eigenvalues();
  // The half solves keep X symmetric in Schur coordinates; the asymmetry left is that of the
  // back transformation, measured on the first solve, and X is symmetrised before each
  // residual, which then needs one long-double product instead of two.
  Eigen::MatrixXd &X = k.wX, &dX = k.wdX, &R = k.wR, &Qs = k.wQ;
  Qs = 0.5 * (Q + Q.transpose());
  R = -Qs;
  ERMCSI_RETURN_IF_ERROR(k.solve_symmetric(R, &X));
  LyapunovSolution s;
  const double xnorm = X.norm();
  s.symmetry_error = xnorm > 0.0 ? (X - X.transpose()).norm() / xnorm : 0.0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i) X(i, j) = X(j, i) = 0.5 * (X(i, j) + X(j, i));
  bool have_residual = false;
  for (int step = 0; step < options.refinement_steps; ++step) {
    residual_long_dots_symmetric(A, X, Qs, &R);
    R *= -1.0;
    ERMCSI_RETURN_IF_ERROR(k.solve_symmetric(R, &dX));
    s.refinement_steps = step + 1;
    if (step + 1 < options.refinement_steps) {
      X += 0.5 * (dX + dX.transpose());  // stays exactly symmetric
      continue;
    }
    R *= -1.0;  // exact: R(X) again
    const double bound = refine_update_with_residual(A, &dX, &X, &R, &k.wS);
    // Keep the shortcut's error under 0.1 % of the residual it reports; otherwise (an
    // ill-conditioned solve whose correction is not small) the long-double pass.
    have_residual = bound <= 1e-3 * R.norm();
  }
  s.P = X;
  if (!have_residual) residual_long_dots_symmetric(A, X, Qs, &R);
  s.residual = R.norm();
  ERMCSI_RETURN_IF_ERROR(set_conditioning(A, A.norm(), X.norm(), Qs.norm(), options,
                                          [&k] { return k.estimate_inverse_norm1_symmetric(); },
                                          &s));
  return s;
}

}  // namespace

namespace {

// Validation and the choice of path shared by solve_lyapunov and its Eigen-only twin:
// lapack_schur lets the large path take LAPACK's Schur form when the build has it.
// eigenvalues (n >= kLargeOrder only): λ(A) from the Schur form the solve computed anyway.
Expected<LyapunovSolution> solve_validated(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                           const LyapunovOptions& options, bool lapack_schur,
                                           Eigen::VectorXcd* eigenvalues = nullptr) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(validate_inputs(A, Q));
  if (A.rows() <= kSmallOrder) return solve_lyapunov_in<kSmallOrder>(A, Q, options);
  if (A.rows() < kLargeOrder) return solve_lyapunov_in<Eigen::Dynamic>(A, Q, options);
  return solve_large(A, Q, options, lapack_schur, eigenvalues);
}

}  // namespace

Expected<LyapunovSolution> solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                          const LyapunovOptions& options) {
  return solve_validated(A, Q, options, true);
}

namespace detail {

Expected<LyapunovSolution> solve_lyapunov_eigen_schur(const Eigen::MatrixXd& A,
                                                      const Eigen::MatrixXd& Q,
                                                      const LyapunovOptions& options) {
  // As solve_lyapunov (the same residual kernels), only the Schur form always from Eigen.
  return solve_validated(A, Q, options, false);
}

int lyapunov_large_order() { return kLargeOrder; }

const char* lyapunov_schur_method(int n) {
  return n >= kLargeOrder && lapack::available() ? "lapack dhseqr" : "eigen";
}

}  // namespace detail

Status LyapOptions::Validate() const {
  ERMCSI_RETURN_IF_ERROR(solver.Validate());
  return require_in_range("residual_tolerance", residual_tolerance, 0.0, 1e-3, true, false);
}

Expected<LyapResult> lyap(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                          const LyapOptions& options) {
  ERMCSI_RETURN_IF_ERROR(options.Validate());
  ERMCSI_RETURN_IF_ERROR(validate_inputs(A, Q));
  LyapResult r;
  // From order kLargeOrder on, λ(A) come from the solver's own Schur form (a second
  // decomposition cost ~60 % of the solve's); below it, from Eigen::EigenSolver as before.
  const bool large = A.rows() >= kLargeOrder;
  if (!large) {
    const Eigen::EigenSolver<Eigen::MatrixXd> eig(A, false);
    if (eig.info() != Eigen::Success)
      return numerical_failure("lyap: the eigenvalues of A did not converge");
    r.eigenvalues = eig.eigenvalues();
  }
  auto s = large ? solve_validated(A, Q, options.solver, true, &r.eigenvalues)
                 : solve_lyapunov(A, Q, options.solver);
  if (!s) return s.error();
  r.spectral_abscissa = r.eigenvalues.real().maxCoeff();
  r.hurwitz = r.spectral_abscissa < 0.0;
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
