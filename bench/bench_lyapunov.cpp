// Time per Lyapunov solve (eq. 14) at the defaults, checks included (residual in long double,
// symmetry, the 1-norm condition estimate; one refinement step): the 4x4 paper case, the 14x14
// reference model of a 7-joint arm (Eigen's Schur form, the full equation: n < 16), 60x60 and
// 100x100 dense Hurwitz cases (n >= 16: the symmetric half solves, the symmetric condition
// estimate, Eigen's Francis QR with inlined reflectors, or LAPACK's Schur form when linked), and
// for comparison the exact condition (SVD of the 16x16 Kronecker operator,
// LyapunovOptions::kronecker_max_order = 16), the 60x60 solve without refinement and the 60x60
// solve on Eigen's algorithm (the path without LAPACK). From n = 16 to 128 the factors and
// workspaces stay allocated per thread between calls, so these loops measure the steady state.
// SciPy's solve_continuous_lyapunov on this machine: 19.3 µs (4x4) and 1.22 ms (60x60).
#include <benchmark/benchmark.h>

#include <random>

#include "design/lyapunov_internal.h"
#include "ermcsi/design/compensator.h"
#include "ermcsi/design/lyapunov.h"

namespace {

Eigen::MatrixXd dense_hurwitz(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = g(rng) / std::sqrt(double(n));
  // Shift the spectrum (radius ~1) into the left half plane.
  return M - 2.0 * Eigen::MatrixXd::Identity(n, n);
}

void BM_LyapunovPaper4x4(benchmark::State& state) {
  auto r = ermcsi::synthesize(ermcsi::DesignOptions::paper());
  const Eigen::MatrixXd A = r->model.Abar, Q = r->Q;
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q));
}
BENCHMARK(BM_LyapunovPaper4x4);

void BM_LyapunovPaper4x4ExactCondition(benchmark::State& state) {
  auto r = ermcsi::synthesize(ermcsi::DesignOptions::paper());
  const Eigen::MatrixXd A = r->model.Abar, Q = r->Q;
  ermcsi::LyapunovOptions o;
  o.kronecker_max_order = 16;
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q, o));
}
BENCHMARK(BM_LyapunovPaper4x4ExactCondition);

// The paper's design for a 7-joint arm (DesignOptions::paper(7)): its 14x14 reference model and Q.
void BM_LyapunovArm14(benchmark::State& state) {
  auto r = ermcsi::synthesize(ermcsi::DesignOptions::paper(7));
  const Eigen::MatrixXd A = r->model.Abar, Q = r->Q;
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q));
}
BENCHMARK(BM_LyapunovArm14);

void BM_LyapunovDense60(benchmark::State& state) {
  const Eigen::MatrixXd A = dense_hurwitz(60, 42);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(60, 60);
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q));
}
BENCHMARK(BM_LyapunovDense60)->Unit(benchmark::kMillisecond);

void BM_LyapunovDense60NoRefinement(benchmark::State& state) {
  const Eigen::MatrixXd A = dense_hurwitz(60, 42);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(60, 60);
  ermcsi::LyapunovOptions o;
  o.refinement_steps = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q, o));
}
BENCHMARK(BM_LyapunovDense60NoRefinement)->Unit(benchmark::kMillisecond);

void BM_LyapunovDense60EigenSchur(benchmark::State& state) {
  const Eigen::MatrixXd A = dense_hurwitz(60, 42);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(60, 60);
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::detail::solve_lyapunov_eigen_schur(A, Q));
}
BENCHMARK(BM_LyapunovDense60EigenSchur)->Unit(benchmark::kMillisecond);

void BM_LyapunovDense100(benchmark::State& state) {
  const Eigen::MatrixXd A = dense_hurwitz(100, 42);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(100, 100);
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::solve_lyapunov(A, Q));
}
BENCHMARK(BM_LyapunovDense100)->Unit(benchmark::kMillisecond);

void BM_SynthesizePaper(benchmark::State& state) {
  const auto o = ermcsi::DesignOptions::paper();
  for (auto _ : state) benchmark::DoNotOptimize(ermcsi::synthesize(o));
}
BENCHMARK(BM_SynthesizePaper)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
