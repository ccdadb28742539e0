// The Lyapunov solver's large-order path (n >= 16: the long-double residual dot kernels, the
// four-sum triangular updates, and LAPACK's real Schur form in a build with ERMCSI_WITH_LAPACK=ON)
// against the long-double Kronecker solve where that is cheap, against Eigen's long-double
// products, and (with LAPACK) against the same solver on Eigen's Schur form, a second,
// independent factorisation. Without LAPACK (the default build) both solves would run on Eigen's
// Schur form and agree trivially, so that comparison is not made: the case then checks each
// solve on its own and says in a warning that the comparison did not run.
#include <catch2/catch.hpp>

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "design/lapack_schur.h"
#include "design/lyapunov_internal.h"
#include "ermcsi/design/lyapunov.h"
#include "support/random_matrices.h"

namespace {

double rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / b.norm(); }

using ermcsi_test::hurwitz_dense;
using ermcsi_test::hurwitz_pairs;
using ermcsi_test::random_spd;

const char* expected_schur() { return ermcsi::lapack::available() ? "lapack dhseqr" : "eigen"; }

}  // namespace

TEST_CASE("Lyapunov large path: residual and symmetry at n 16-100, and in LAPACK builds only "
          "the same P as on Eigen's Schur form", "[lyapunov]") {
  REQUIRE(ermcsi::detail::lyapunov_large_order() == 16);
  const bool compare = ermcsi::lapack::available();
  if (!compare)
    WARN("built without LAPACK (ERMCSI_WITH_LAPACK=OFF): the LAPACK-vs-Eigen comparison is not "
         "run, both solves would use Eigen's Schur form");
  for (int n : {16, 17, 33, 60, 100}) {
    for (int kind = 0; kind < 2; ++kind) {
      const unsigned seed = 500u + 7u * static_cast<unsigned>(n) + static_cast<unsigned>(kind);
      const Eigen::MatrixXd A = kind == 0 ? hurwitz_pairs(n, seed) : hurwitz_dense(n, seed);
      const Eigen::MatrixXd Q = random_spd(n, seed + 1);
      auto s = ermcsi::solve_lyapunov(A, Q);
      auto e = ermcsi::detail::solve_lyapunov_eigen_schur(A, Q);
      REQUIRE((s.ok() && e.ok()));
      INFO("n " << n << " kind " << kind << " condition " << s->condition);
      CHECK(std::string(ermcsi::detail::lyapunov_schur_method(n)) == expected_schur());
      CHECK(s->relative_residual <= 1e-15);
      CHECK(s->symmetry_error <= std::max(1e-13, s->condition * 1e-15));
      CHECK(s->condition_method == "1-norm estimate");
      if (!compare) continue;
      // Both are backward stable solves of the same problem, each within ~κε of the true P
      // (κ = condition, an upper bound): the two differ by at most about twice that.
      CHECK(rel(s->P, e->P) <= std::max(1e-13, 2.0 * s->condition * 1e-16));
      // The 1-norm estimates run on two different (orthogonally similar) Schur forms: the
      // estimator may take other iterates, but both bound the same ‖Ω⁻¹‖₁ from below.
      CHECK(s->sep / e->sep >= 0.5);
      CHECK(s->sep / e->sep <= 2.0);
    }
  }
}

TEST_CASE("Lyapunov large path: agrees with the long-double Kronecker solve at n = 16",
          "[lyapunov]") {
  const Eigen::MatrixXd A = hurwitz_pairs(16, 71);
  const Eigen::MatrixXd Q = random_spd(16, 72);
  auto s = ermcsi::solve_lyapunov(A, Q);
  auto k = ermcsi::solve_lyapunov_kronecker(A, Q);
  REQUIRE((s.ok() && k.ok()));
  INFO("condition " << s->condition);
  CHECK(std::string(ermcsi::detail::lyapunov_schur_method(16)) == expected_schur());
  // The tolerance of the 12x12 test in test_lyapunov.cpp.
  CHECK(rel(s->P, *k) <= std::max(1e-13, s->condition * 1e-15));
}

TEST_CASE("Lyapunov large path: the residual dot kernels match Eigen's long-double products",
          "[lyapunov]") {
  using LMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  for (int n : {16, 61}) {  // even and odd n (the kernels pair up columns)
    const Eigen::MatrixXd A = hurwitz_dense(n, 90 + n);
    const Eigen::MatrixXd Q = random_spd(n, 91 + n);
    auto s = ermcsi::solve_lyapunov(A, Q);
    REQUIRE(s.ok());
    const LMatrix Al = A.cast<long double>(), Pl = s->P.cast<long double>();
    const LMatrix R = Al.transpose() * Pl + Pl * Al + Q.cast<long double>();
    const double reference = static_cast<double>(R.norm());
    // Both sum the same products in long double in different orders: they differ by about
    // n·u_ld·(2‖A‖‖P‖ + ‖Q‖) per entry, u_ld = 2⁻⁶⁴ (the entries are ~u_d·‖A‖‖P‖ themselves).
    const double slack = 4.0 * n * n * std::numeric_limits<long double>::epsilon() *
                         (2.0 * A.norm() * s->P.norm() + Q.norm());
    INFO("n " << n << " residual " << s->residual << " reference " << reference);
    CHECK(std::abs(s->residual - reference) <= 1e-3 * reference + slack);
  }
}

TEST_CASE("Lyapunov large path: bad input and a singular operator are refused as before",
          "[lyapunov]") {
  Eigen::MatrixXd A = hurwitz_dense(20, 3);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(20, 20);
  A(4, 7) = std::numeric_limits<double>::infinity();
  auto bad = ermcsi::solve_lyapunov(A, I);
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().code == ermcsi::ErrorCode::kInvalidInput);
  CHECK_THAT(bad.message(), Catch::Contains("A: has a non-finite entry"));
  // Eigenvalues ±1 (and −2 ... ): λ_1 + λ_2 = 0 makes AᵀX + XA singular.
  Eigen::MatrixXd S = -2.0 * I;
  S(0, 0) = 1.0;
  S(1, 1) = -1.0;
  S.topRightCorner(10, 10).setConstant(0.1);  // not diagonal: the QR iteration has work to do
  auto singular = ermcsi::solve_lyapunov(S, I);
  REQUIRE_FALSE(singular.ok());
  CHECK(singular.error().code == ermcsi::ErrorCode::kNumericalFailure);
  CHECK_THAT(singular.message(), Catch::Contains("singular"));
}
