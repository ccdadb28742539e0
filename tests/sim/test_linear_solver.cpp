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

namespace {

// A Jacobian shaped like the paper's two-joint loops: a dense core of n1 states, filter blocks
// (1 x 1 and 2 x 2) that each read only a few core columns, and filter-to-core coupling only in
// the joint-acceleration rows. `active_rows` of those carry entries in this Jacobian (a
// saturated joint has none), and `extra` adds core columns a block reads only from now on.
Eigen::MatrixXd paper_like_jacobian(int n1, const std::vector<int>& blocks,
                                    const std::vector<int>& active_rows, int extra,
                                    std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_int_distribution<int> pick(0, n1 - 1);
  int nz = 0;
  for (int b : blocks) nz += b;
  const int n = n1 + nz;
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  J.topLeftCorner(n1, n1) = 50.0 * Eigen::MatrixXd::NullaryExpr(n1, n1, [&] { return g(rng); });
  int off = n1;
  for (size_t k = 0; k < blocks.size(); ++k) {
    const int b = blocks[k];
    const int cols[] = {static_cast<int>(k) % n1, (static_cast<int>(k) + 3) % n1};
    for (int r = 0; r < b; ++r) {
      for (int c : cols) J(off + r, c) = 30.0 * g(rng);
      for (int e = 0; e < extra; ++e) J(off + r, pick(rng)) = 30.0 * g(rng);
      for (int q = 0; q < b; ++q) J(off + r, off + q) = -20.0 * std::abs(g(rng)) - (r == q ? 5 : 0);
    }
    off += b;
  }
  for (int r : active_rows)
    for (int j = n1; j < n; ++j) J(r, j) = 1e3 * g(rng);
  return J;
}

// Setup and solve of I − γJ through the SUNDIALS interface, for a Jacobian just written.
Eigen::VectorXd solve_with(SUNLinearSolver LS, SUNMatrix A, double gamma,
                           const Eigen::VectorXd& rhs, SUNContext ctx) {
  const int n = static_cast<int>(rhs.size());
  N_Vector x = N_VNew_Serial(n, ctx), b = N_VNew_Serial(n, ctx);
  for (int i = 0; i < n; ++i) NV_Ith_S(b, i) = rhs(i);
  SUNMatrix M = SUNMatClone(A);
  REQUIRE(SUNMatCopy(A, M) == 0);
  REQUIRE(SUNMatScaleAddI(-gamma, M) == 0);
  REQUIRE(SUNLinSolSetup(LS, M) == 0);
  REQUIRE(SUNLinSolSolve(LS, M, x, b, 0.0) == 0);
  Eigen::VectorXd out = Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(x), n);
  SUNMatDestroy(M);
  N_VDestroy(x);
  N_VDestroy(b);
  return out;
}

}  // namespace

TEST_CASE(
    "Schur solver on the paper loops' structure: fixed and run-time sizes against the dense LU",
    "[sim][linear-solver]") {
  Fixture f;
  // Core sizes 8, 10, 12 take the compile-time path, 7 only the run-time one; the type-2 filter
  // layout (2m·mn first-order and as many second-order blocks) for two joints.
  const int n1 = GENERATE(7, 8, 10, 12);
  std::vector<int> blocks(8, 1);
  blocks.insert(blocks.end(), 8, 2);
  const int n = n1 + 24;
  std::mt19937 rng(static_cast<unsigned>(11 + n1));
  SUNMatrix A = ermcsi::make_eigen_matrix(n, f.ctx);
  SUNLinearSolver fixed = ermcsi::make_eigen_linear_solver(n, n1, blocks, f.ctx, true);
  SUNLinearSolver dynamic = ermcsi::make_eigen_linear_solver(n, n1, blocks, f.ctx, false);
  SUNLinearSolver dense = ermcsi::make_eigen_linear_solver(n, n, {}, f.ctx);
  REQUIRE(fixed);
  REQUIRE(dynamic);
  REQUIRE(dense);
  // A run's sequence of Jacobians: both joints coupled, one saturated (its row empty), no
  // coupling at all, and blocks reading new core columns, each reused for several γ.
  const std::vector<std::vector<int>> active = {{1, 3}, {3}, {}, {1, 3}, {1}};
  const int extra[] = {0, 0, 0, 2, 1};
  std::normal_distribution<double> g(0.0, 1.0);
  for (size_t s = 0; s < active.size(); ++s) {
    const Eigen::MatrixXd J = paper_like_jacobian(n1, blocks, active[s], extra[s], rng);
    Eigen::Map<Eigen::MatrixXd>(ermcsi::eigen_matrix_jacobian_storage(A), n, n) = J;
    for (double gamma : {1e-3, 4e-2, 2.5e-4}) {
      const Eigen::VectorXd rhs = Eigen::VectorXd::NullaryExpr(n, [&] { return g(rng); });
      const Eigen::VectorXd xf = solve_with(fixed, A, gamma, rhs, f.ctx);
      const Eigen::VectorXd xd = solve_with(dynamic, A, gamma, rhs, f.ctx);
      const Eigen::VectorXd xl = solve_with(dense, A, gamma, rhs, f.ctx);
      const Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n) - gamma * J;
      const Eigen::VectorXd ref = M.fullPivLu().solve(rhs);
      INFO("n1 " << n1 << ", Jacobian " << s << ", gamma " << gamma);
      // The two sizes do the same arithmetic in the same order: equal to the last bit.
      CHECK((xf.array() == xd.array()).all());
      // Backward-stable LU solves of a system with cond < 1e4 (checked): 1e-12 relative.
      const auto sv = M.jacobiSvd().singularValues();
      REQUIRE(sv(0) / sv(n - 1) < 1e4);
      CHECK(relative_error(xf, ref) < 1e-12);
      CHECK(relative_error(xl, ref) < 1e-12);
      CHECK((M * xf - rhs).norm() < 1e-12 * (M.norm() * xf.norm() + rhs.norm()));
    }
  }
  SUNLinSolFree(fixed);
  SUNLinSolFree(dynamic);
  SUNLinSolFree(dense);
  SUNMatDestroy(A);
}

TEST_CASE("Schur solver refuses blocks that do not fill the filter part", "[sim][linear-solver]") {
  Fixture f;
  CHECK(ermcsi::make_eigen_linear_solver(10, 6, {1, 2}, f.ctx) == nullptr);  // 3 of 4 rows
  CHECK(ermcsi::make_eigen_linear_solver(10, 6, {2, 0, 2}, f.ctx) == nullptr);
  SUNLinearSolver ok = ermcsi::make_eigen_linear_solver(10, 6, {2, 2}, f.ctx);
  CHECK(ok != nullptr);
  SUNLinSolFree(ok);
}
