// The Schur-complement linear solver and the lazy I − γJ matrix against a dense Eigen solve,
// through the SUNDIALS interface CVODE uses (zero, Jacobian fill, copy, scale-add-identity,
// setup, solve).
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <random>

#include "sim/eigen_linear_solver.h"

namespace {

struct Fixture {
  SUNContext ctx = nullptr;
  Fixture() { SUNContext_Create(nullptr, &ctx); }
  ~Fixture() { SUNContext_Free(&ctx); }
};

// A Jacobian with the closed loop's structure: dense core (n1) and core-to-filter coupling,
// block-diagonal filter dynamics, and filter-to-core coupling only in the given rows.
Eigen::MatrixXd structured_jacobian(int n1, const std::vector<int>& blocks,
                                    const std::vector<int>& coupled_rows, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  int nz = 0;
  for (int b : blocks) nz += b;
  const int n = n1 + nz;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n1; ++j)
    for (int i = 0; i < n; ++i) J(i, j) = 50.0 * g(rng);
  for (int r : coupled_rows)
    for (int j = n1; j < n; ++j) J(r, j) = 1e3 * g(rng);
  int off = n1;
  for (int b : blocks) {
    for (int r = 0; r < b; ++r)
      for (int q = 0; q < b; ++q) J(off + r, off + q) = -20.0 * std::abs(g(rng)) - (r == q ? 5 : 0);
    off += b;
  }
  return J;
}

double relative_error(const Eigen::VectorXd& x, const Eigen::VectorXd& ref) {
  return (x - ref).norm() / ref.norm();
}

}  // namespace

TEST_CASE("Schur linear solver equals a dense solve of I - gamma J", "[sim][linear-solver]") {
  Fixture f;
  std::mt19937 rng(3);
  const int n1 = 6;
  const std::vector<int> blocks = {1, 2, 1, 2, 3};
  const Eigen::MatrixXd J = structured_jacobian(n1, blocks, {1, 4}, rng);
  const int n = static_cast<int>(J.rows());
  for (const bool schur : {true, false}) {
    SUNMatrix A = ermcsi::make_eigen_matrix(n, f.ctx);
    SUNMatrix saved = SUNMatClone(A);
    SUNLinearSolver LS = ermcsi::make_eigen_linear_solver(n, schur ? n1 : n, blocks, f.ctx);
    N_Vector x = N_VNew_Serial(n, f.ctx), b = N_VNew_Serial(n, f.ctx);
    std::normal_distribution<double> g(0.0, 1.0);
    Eigen::VectorXd rhs(n);
    for (int i = 0; i < n; ++i) rhs(i) = NV_Ith_S(b, i) = g(rng);

    // CVODE's sequence for a new Jacobian, then two setups reusing the saved one.
    REQUIRE(SUNMatZero(A) == 0);
    Eigen::Map<Eigen::MatrixXd>(ermcsi::eigen_matrix_jacobian_storage(A), n, n) = J;
    REQUIRE(SUNMatCopy(A, saved) == 0);
    for (double gamma : {1e-3, 4e-2, 2.5e-4}) {
      if (gamma != 1e-3) REQUIRE(SUNMatCopy(saved, A) == 0);
      REQUIRE(SUNMatScaleAddI(-gamma, A) == 0);
      REQUIRE(SUNLinSolSetup(LS, A) == 0);
      REQUIRE(SUNLinSolSolve(LS, A, x, b, 0.0) == 0);
      const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - gamma * J;
      const Eigen::VectorXd ref = M.fullPivLu().solve(rhs);
      const Eigen::VectorXd sol = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n);
      INFO("schur " << schur << ", gamma " << gamma << ", cond "
                    << M.jacobiSvd().singularValues()(0) / M.jacobiSvd().singularValues()(n - 1));
      // Both are backward-stable LU solves of a well-conditioned system (cond < 1e3 here).
      CHECK(relative_error(sol, ref) < 1e-12);
    }
    // Writing a new Jacobian into A must leave the saved copy untouched.
    Eigen::Map<Eigen::MatrixXd>(ermcsi::eigen_matrix_jacobian_storage(A), n, n) =
        Eigen::MatrixXd::Random(n, n);
    REQUIRE(SUNMatCopy(saved, A) == 0);
    REQUIRE(SUNMatScaleAddI(-1e-3, A) == 0);
    REQUIRE(SUNLinSolSetup(LS, A) == 0);
    REQUIRE(SUNLinSolSolve(LS, A, x, b, 0.0) == 0);
    const Eigen::VectorXd ref = (Eigen::MatrixXd::Identity(n, n) - 1e-3 * J).fullPivLu().solve(rhs);
    CHECK(relative_error(Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n), ref) < 1e-12);

    N_VDestroy(x);
    N_VDestroy(b);
    SUNLinSolFree(LS);
    SUNMatDestroy(saved);
    SUNMatDestroy(A);
  }
}

TEST_CASE("Schur linear solver reports a singular Newton matrix as recoverable",
          "[sim][linear-solver]") {
  Fixture f;
  std::mt19937 rng(5);
  const int n1 = 4;
  const std::vector<int> blocks = {1, 2};
  Eigen::MatrixXd J = structured_jacobian(n1, blocks, {2}, rng);
  const int n = static_cast<int>(J.rows());
  const double gamma = 0.01;
  SUNMatrix A = ermcsi::make_eigen_matrix(n, f.ctx);
  SUNLinearSolver LS = ermcsi::make_eigen_linear_solver(n, n1, blocks, f.ctx);
  SECTION("a singular filter block") {
    J(n1, n1) = 1.0 / gamma;  // 1 − γ J = 0 on the first 1 x 1 block
  }
  SECTION("a singular Schur complement") {
    J.topLeftCorner(n1, n1).setZero();
    J.block(0, n1, n1, n - n1).setZero();
    J.row(0).head(n1).setZero();
    J(0, 0) = 1.0 / gamma;  // row 0 of I − γJ vanishes
  }
  Eigen::Map<Eigen::MatrixXd>(ermcsi::eigen_matrix_jacobian_storage(A), n, n) = J;
  REQUIRE(SUNMatScaleAddI(-gamma, A) == 0);
  CHECK(SUNLinSolSetup(LS, A) > 0);  // positive: CVODE retries with a smaller step
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
}
