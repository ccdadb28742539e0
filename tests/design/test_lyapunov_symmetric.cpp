// The large-order path of the Lyapunov solver (n >= 16): the symmetric half solves, the condition
// estimate on the operator restricted to symmetric matrices, the Schur form with inlined
// reflectors (francis_schur.h) and lyap's eigenvalues from that Schur form, each against a second
// method: the long-double Kronecker solve, the exact operator norms from the Kronecker matrix,
// Eigen::RealSchur and Eigen::EigenSolver.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "design/francis_schur.h"
#include "design/lyapunov_internal.h"
#include "ermcsi/design/lyapunov.h"
#include "support/random_matrices.h"

namespace {

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

#if defined(__SIZEOF_FLOAT128__)
__extension__ typedef __float128 Quad;

// ‖AᵀP + PA + Q‖_F in binary128 (113-bit significand, each product of doubles exact): a
// reference ~2^-49 finer than long double's, so it resolves the large path's residual (about
// u‖A‖‖P‖) to far better than the 0.2 % asked of it below.
double residual_quad(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P, const Eigen::MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  Quad sum2 = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      Quad r = Q(i, j);
      for (int k = 0; k < n; ++k) r += Quad(A(k, i)) * P(k, j) + Quad(P(i, k)) * A(k, j);
      sum2 += r * r;
    }
  return std::sqrt(static_cast<double>(sum2));
}
#endif

using ermcsi_test::hurwitz_dense;
using ermcsi_test::hurwitz_pairs;
using ermcsi_test::random_spd;

// I⊗Mᵀ + Mᵀ⊗I: vec(MᵀX + XM) for column-major vec.
Eigen::MatrixXd kronecker(const Eigen::MatrixXd& M) {
  const int n = static_cast<int>(M.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n * n, n * n);
  for (int c = 0; c < n; ++c) K.block(c * n, c * n, n, n) += M.transpose();
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      K.block(r * n, c * n, n, n) += M(c, r) * Eigen::MatrixXd::Identity(n, n);
  return K;
}

// Orthonormal basis of the symmetric n x n matrices as columns of vec: E_ii and (E_ij + E_ji)/√2.
Eigen::MatrixXd symmetric_basis(int n) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n * n, n * (n + 1) / 2);
  int m = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i, ++m) {
      const double v = i == j ? 1.0 : std::sqrt(0.5);
      B(j * n + i, m) = v;
      B(i * n + j, m) = v;
    }
  return B;
}

// Two spectra agree to tol·max|λ|, compared after sorting by (Re λ, |Im λ|).
bool same_spectrum(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b, double tol) {
  if (a.size() != b.size()) return false;
  auto sorted = [](const Eigen::VectorXcd& v) {
    std::vector<std::pair<double, double>> out;
    for (Eigen::Index i = 0; i < v.size(); ++i) out.emplace_back(v(i).real(), std::abs(v(i).imag()));
    std::sort(out.begin(), out.end());
    return out;
  };
  const auto x = sorted(a), y = sorted(b);
  const double scale = a.cwiseAbs().maxCoeff();
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::abs(x[i].first - y[i].first) > tol * scale ||
        std::abs(x[i].second - y[i].second) > tol * scale)
      return false;
  return true;
}

}  // namespace

TEST_CASE("Lyapunov half solve: agrees with the long-double Kronecker solve at n = 16, 17, 20",
          "[lyapunov]") {
  for (int n : {16, 17, 20}) {
    for (int kind = 0; kind < 2; ++kind) {
      const unsigned seed = 900u + 3u * static_cast<unsigned>(n) + static_cast<unsigned>(kind);
      const Eigen::MatrixXd A = kind == 0 ? hurwitz_pairs(n, seed) : hurwitz_dense(n, seed);
      const Eigen::MatrixXd Q = random_spd(n, seed + 1);
      for (int steps : {0, 1}) {
        ermcsi::LyapunovOptions o;
        o.refinement_steps = steps;
        auto s = ermcsi::solve_lyapunov(A, Q, o);
        auto k = ermcsi::solve_lyapunov_kronecker(A, Q);
        REQUIRE((s.ok() && k.ok()));
        INFO("n " << n << " kind " << kind << " steps " << steps << " condition " << s->condition);
        // The tolerance of the 12x12 test in test_lyapunov.cpp: 1e-13 for a well-conditioned
        // problem, cond·1e-15 above that.
        CHECK(rel(s->P, *k) <= std::max(1e-13, s->condition * 1e-15));
        CHECK(s->relative_residual <= 1e-15);
        // Z is symmetric by construction; the back transformation U Z Uᵀ (two products of
        // length-n sums) alone leaves the asymmetry: at most a few n·ε.
        CHECK(s->symmetry_error > 0.0);
        CHECK(s->symmetry_error <= 4.0 * n * 2.2e-16);
      }
    }
  }
}

TEST_CASE("Lyapunov half solve: residual at n = 60 and 100", "[lyapunov]") {
  for (int n : {60, 100}) {
    const Eigen::MatrixXd A = hurwitz_dense(n, 42);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    auto s = ermcsi::solve_lyapunov(A, Q);
    REQUIRE(s.ok());
    INFO("n " << n << " condition " << s->condition);
    // A backward-stable solve with one refinement step in long double reaches the rounding of
    // P itself: ‖R‖/(2‖A‖‖P‖ + ‖Q‖) of order ε/√n to ε; 1e-15 leaves a factor ~5.
    CHECK(s->relative_residual <= 1e-15);
    CHECK(s->refinement_steps == 1);
    CHECK(s->symmetry_error <= 4.0 * n * 2.2e-16);
    // The residual recomputed independently, in long double through Eigen's product.
    using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
    const LMatrix Al = A.cast<long double>(), Pl = s->P.cast<long double>();
    const double r = static_cast<double>(
        (Al.transpose() * Pl + Pl * Al + Q.cast<long double>()).norm());
    CHECK(std::abs(s->residual - r) <= 1e-2 * r + 1e-18 * n * n * s->P.norm());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(s->P, Eigen::EigenvaluesOnly);
    CHECK(es.eigenvalues().minCoeff() > 0.0);  // A Hurwitz, Q ≻ 0 => P ≻ 0
  }
}

#if defined(__SIZEOF_FLOAT128__)
TEST_CASE("Lyapunov large path: the reported residual after 1-3 refinement steps against binary128",
          "[lyapunov]") {
  // The last refinement step's residual is formed from the previous one and the correction
  // (rounding error of the update exact by TwoSum), or by a long-double pass when that is not
  // accurate to 0.1 %; both must match the binary128 residual. The near-singular case (an
  // eigenvalue pair at distance 1e-6 from the imaginary axis, condition ~1e7) makes the
  // correction large.
  struct Case { const char* name; Eigen::MatrixXd A; };
  Eigen::MatrixXd near = hurwitz_pairs(24, 5);
  near += (std::abs(Eigen::EigenSolver<Eigen::MatrixXd>(near).eigenvalues().real().maxCoeff()) -
           1e-6) * Eigen::MatrixXd::Identity(24, 24);
  const std::vector<Case> cases = {{"dense 24", hurwitz_dense(24, 3)},
                                   {"dense 60", hurwitz_dense(60, 42)},
                                   {"pairs 40", hurwitz_pairs(40, 9)},
                                   {"near-singular 24", near}};
  for (const Case& c : cases)
    for (int steps : {1, 2, 3}) {
      const int n = static_cast<int>(c.A.rows());
      const Eigen::MatrixXd Q = random_spd(n, 11);
      ermcsi::LyapunovOptions o;
      o.refinement_steps = steps;
      auto s = ermcsi::solve_lyapunov(c.A, Q, o);
      REQUIRE(s.ok());
      INFO(c.name << ", steps " << steps << ", condition " << s->condition);
      CHECK(s->refinement_steps == steps);
      const double r = residual_quad(c.A, s->P, 0.5 * (Q + Q.transpose()));
      // 0.2 %: the shortcut's own bound is 0.1 %; the long-double pass's rounding errors
      // (~2^-64‖A‖‖P‖ each, random in sign) are ~1e-4 of these residuals (relative residuals
      // 6e-18 to 9e-18). Measured: at most 1.7e-4 over these twelve solves.
      CHECK(std::abs(s->residual - r) <= 2e-3 * r);
    }
}
#endif

TEST_CASE("Lyapunov symmetric condition estimate: a lower bound of the exact symmetric 1-norm, "
          "and within a factor n of 1/sep",
          "[lyapunov]") {
  for (int n : {16, 18}) {
    const Eigen::MatrixXd A = n == 16 ? hurwitz_pairs(n, 5) : hurwitz_dense(n, 6);
    const Eigen::MatrixXd Q = random_spd(n, 7);
    auto s = ermcsi::solve_lyapunov(A, Q);
    REQUIRE(s.ok());
    REQUIRE(s->condition_method == "1-norm estimate");
    const double estimate = 1.0 / s->sep;
    // The exact ‖Ω_T,sym⁻¹‖₁ in the Schur coordinates the estimator works in: the maximum of
    // Σ|Ω_T⁻¹(V)| over the vertices V = E_ii, (E_ij + E_ji)/2 of the symmetric unit ball.
    Eigen::MatrixXd T, U;
    REQUIRE(ermcsi::francis::real_schur(A, &T, &U).ok());
    const Eigen::MatrixXd Kinv = kronecker(T).inverse();
    double exact1 = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) {
        const Eigen::VectorXd image = i == j ? Eigen::VectorXd(Kinv.col(j * n + i))
                                             : 0.5 * (Kinv.col(j * n + i) + Kinv.col(i * n + j));
        exact1 = std::max(exact1, image.cwiseAbs().sum());  // ‖V‖₁ = 1
      }
    INFO("n " << n << " estimate " << estimate << " exact " << exact1);
    // Every iterate of the Hager estimator is ‖Ω⁻¹x‖₁/‖x‖₁ for a feasible x: a lower bound,
    // up to the rounding of the solves; usually exact, within a factor 3 in Higham's tests.
    CHECK(estimate <= exact1 * (1.0 + 1e-10));
    CHECK(estimate >= exact1 / 3.0);
    // sep on symmetric matrices is the full sep for Hurwitz A (Byers & Nash 1987: the
    // minimising X is symmetric when the eigenvalues' real parts have one sign): SVD of the
    // Kronecker operator against SVD of its restriction to the symmetric subspace.
    const Eigen::MatrixXd K = kronecker(A);
    const Eigen::MatrixXd B = symmetric_basis(n);
    const double sep = Eigen::BDCSVD<Eigen::MatrixXd>(K).singularValues().minCoeff();
    const double sep_sym = Eigen::BDCSVD<Eigen::MatrixXd>(K * B).singularValues().minCoeff();
    CHECK(sep_sym == Approx(sep).epsilon(1e-10));
    // 1-norm and 2-norm of n²-vectors differ by at most n, so the estimate of sep lies within
    // [sep/n, n·sep] (Schur coordinates keep the 2-norm).
    CHECK(s->sep >= sep / n);
    CHECK(s->sep <= sep * n);
  }
}

TEST_CASE("Francis real Schur form: reconstructs A, orthogonal U, the eigenvalues of Eigen's",
          "[lyapunov]") {
  for (int n : {16, 33, 60, 100}) {
    const Eigen::MatrixXd A = n == 33 ? hurwitz_pairs(n, 8) : hurwitz_dense(n, 9 + n);
    Eigen::MatrixXd T, U;
    REQUIRE(ermcsi::francis::real_schur(A, &T, &U).ok());
    INFO("n " << n);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
    // Backward stable: ‖U T Uᵀ − A‖ and ‖UᵀU − I‖ of order n·ε (Eigen's own: the same).
    CHECK(rel(U * T * U.transpose(), A) <= 10.0 * n * 2.2e-16);
    CHECK((U.transpose() * U - I).norm() <= 10.0 * n * 2.2e-16);
    // Quasi-triangular with exact zeros: nothing below the subdiagonal, and no two adjacent
    // subdiagonal entries (blocks of order at most 2), each 2x2 block a complex pair.
    for (int j = 0; j < n; ++j)
      for (int i = j + 2; i < n; ++i) CHECK(T(i, j) == 0.0);
    for (int i = 0; i + 1 < n; ++i) {
      if (T(i + 1, i) == 0.0) continue;
      if (i + 2 < n) CHECK(T(i + 2, i + 1) == 0.0);
      const double p = 0.5 * (T(i, i) - T(i + 1, i + 1));
      CHECK(p * p + T(i + 1, i) * T(i, i + 1) < 0.0);
    }
    // The same eigenvalues as Eigen's (sorted, to 1e-12·max|λ|). T itself is not compared:
    // Eigen leaves a complex pair's 2x2 block unstandardised, so its entries depend on rounding.
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    Eigen::VectorXcd mine(n);
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n && T(i + 1, i) != 0.0) {
        const double re = 0.5 * (T(i, i) + T(i + 1, i + 1)), h = 0.5 * (T(i, i) - T(i + 1, i + 1));
        const double im = std::sqrt(-(h * h + T(i + 1, i) * T(i, i + 1)));
        mine(i) = {re, im};
        mine(i + 1) = {re, -im};
        ++i;
      } else {
        mine(i) = T(i, i);
      }
    }
    CHECK(same_spectrum(mine, es.eigenvalues(), 1e-12));
  }
  // The zero matrix: T = 0, U = I (as Eigen).
  Eigen::MatrixXd T, U;
  REQUIRE(ermcsi::francis::real_schur(Eigen::MatrixXd::Zero(20, 20), &T, &U).ok());
  CHECK(T.isZero(0.0));
  CHECK(U.isIdentity(0.0));
}

TEST_CASE("lyap n >= 16: eigenvalues from the solver's Schur form match Eigen::EigenSolver",
          "[design][lyap]") {
  for (int n : {16, 60}) {
    const Eigen::MatrixXd A = hurwitz_dense(n, 77 + n);
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    auto r = ermcsi::lyap(A, Q);
    REQUIRE(r);
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
    CHECK(same_spectrum(r->eigenvalues, es.eigenvalues(), 1e-12));
    CHECK(r->spectral_abscissa == Approx(es.eigenvalues().real().maxCoeff()).epsilon(1e-12));
    CHECK(r->hurwitz);
    CHECK(r->passed());
  }
  // A non-Hurwitz A at n = 20: still a verdict (one eigenvalue moved to +1).
  Eigen::MatrixXd A = hurwitz_dense(20, 3);
  A(0, 0) += 4.0;
  auto r = ermcsi::lyap(A, Eigen::MatrixXd::Identity(20, 20));
  REQUIRE(r);
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  CHECK(r->spectral_abscissa == Approx(es.eigenvalues().real().maxCoeff()).epsilon(1e-12));
  CHECK(r->hurwitz == (es.eigenvalues().real().maxCoeff() < 0.0));
}

TEST_CASE("Lyapunov large path: the per-thread workspaces carry nothing from one call to the next",
          "[lyapunov]") {
  // Same inputs, same outputs, bit for bit, whatever was solved in between on this thread: a
  // different order, a refused (singular) problem, an order above the cached range.
  const Eigen::MatrixXd A = hurwitz_dense(60, 42);
  const Eigen::MatrixXd Q = random_spd(60, 43);
  auto first = ermcsi::solve_lyapunov(A, Q);
  REQUIRE(first.ok());
  REQUIRE(ermcsi::solve_lyapunov(hurwitz_pairs(17, 1), random_spd(17, 2)).ok());
  Eigen::MatrixXd S = -2.0 * Eigen::MatrixXd::Identity(20, 20);
  S(0, 0) = 1.0;
  S(1, 1) = -1.0;  // λ_0 + λ_1 = 0: singular
  REQUIRE_FALSE(ermcsi::solve_lyapunov(S, Eigen::MatrixXd::Identity(20, 20)).ok());
  REQUIRE(ermcsi::solve_lyapunov(hurwitz_dense(130, 5), Eigen::MatrixXd::Identity(130, 130)).ok());
  auto again = ermcsi::solve_lyapunov(A, Q);
  REQUIRE(again.ok());
  CHECK(again->P == first->P);
  CHECK(again->sep == first->sep);
  CHECK(again->residual == first->residual);
  CHECK(again->symmetry_error == first->symmetry_error);
}
