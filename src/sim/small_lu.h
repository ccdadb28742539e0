// Internal: LU with partial pivoting (PartialPivLU's pivoting rule) of the small dense Schur
// complement of the closed loop's Newton matrix, 8 x 8 to 12 x 12 for two joints.
//
// Hand-written because Eigen's dynamic-size LU and triangular solves are blocked for large
// matrices: at this size they spent ~40k instructions per factorisation and ~2k per solve
// (callgrind), several times the arithmetic. N > 0 fixes the size at compile time, so that the
// short loops are unrolled and vectorised; N = 0 takes the size from resize(). Both do the same
// arithmetic in the same order (every vectorised loop is element-wise), so their results are
// bit-identical; tests/sim/test_linear_solver.cpp checks that.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

// Full unrolling of the triangular solves at a compile-time size: a straight line of 2·N²/2
// multiply-subtracts instead of N short loops with their vectorisation prologues.
#if defined(__GNUC__) && !defined(__clang__)
#define ERMCSI_SMALL_LU_UNROLL _Pragma("GCC unroll 16")
#else
#define ERMCSI_SMALL_LU_UNROLL
#endif

namespace ermcsi::detail {

template <int N>
class SmallLu {
  static_assert(N >= 0, "N = 0 is the run-time size");

 public:
  static constexpr bool kFixed = N > 0;

  void resize(int n) {
    if constexpr (!kFixed) {
      n_ = n;
      a_.assign(static_cast<size_t>(n) * static_cast<size_t>(n), 0.0);
      piv_.assign(static_cast<size_t>(n), 0);
    }
  }
  int size() const {
    if constexpr (kFixed) return N;
    return n_;
  }
  double& at(int i, int j) { return a_[static_cast<size_t>(j * size() + i)]; }
  const double& at(int i, int j) const { return a_[static_cast<size_t>(j * size() + i)]; }
  /// Column j of the matrix (column-major storage).
  double* col(int j) { return a_.data() + static_cast<size_t>(j * size()); }

  /// Factorises the matrix held in at(·,·), in place. Returns 0, or the 1-based index of the first
  /// zero or non-finite pivot.
  long factor() {
    const int n = size();
    double* a = a_.data();
    for (int k = 0; k < n; ++k) {
      int p = k;
      double best = std::abs(a[k * n + k]);
      for (int i = k + 1; i < n; ++i)
        if (std::abs(a[k * n + i]) > best) {
          best = std::abs(a[k * n + i]);
          p = i;
        }
      piv_[static_cast<size_t>(k)] = p;
      if (!(best > 0.0) || !std::isfinite(best)) return k + 1;
      if (p != k)
        for (int j = 0; j < n; ++j) std::swap(a[j * n + k], a[j * n + p]);
      const double inv = 1.0 / a[k * n + k];
      double* __restrict lk = a + k * n;
      for (int i = k + 1; i < n; ++i) lk[i] *= inv;
      for (int j = k + 1; j < n; ++j) {
        double* __restrict cj = a + j * n;
        const double akj = cj[k];
        for (int i = k + 1; i < n; ++i) cj[i] -= lk[i] * akj;
      }
    }
    for (int k = 0; k < n; ++k)
      if (!std::isfinite(a[k * n + k])) return k + 1;
    return 0;
  }

  /// x := A⁻¹ x (x must not point into the factor).
  void solve(double* __restrict x) const {
    const int n = size();
    for (int k = 0; k < n; ++k) {
      const int p = piv_[static_cast<size_t>(k)];
      if (p != k) std::swap(x[k], x[p]);
    }
    const double* __restrict a = a_.data();
    ERMCSI_SMALL_LU_UNROLL
    for (int j = 0; j < n; ++j) {
      const double xj = x[j];
      const double* __restrict cj = a + j * n;
      ERMCSI_SMALL_LU_UNROLL
      for (int i = j + 1; i < n; ++i) x[i] -= cj[i] * xj;
    }
    ERMCSI_SMALL_LU_UNROLL
    for (int j = n - 1; j >= 0; --j) {
      x[j] /= a[j * n + j];
      const double xj = x[j];
      const double* __restrict cj = a + j * n;
      ERMCSI_SMALL_LU_UNROLL
      for (int i = 0; i < j; ++i) x[i] -= cj[i] * xj;
    }
  }

 private:
  using Values = std::conditional_t<kFixed, std::array<double, static_cast<size_t>(N) * N>,
                                    std::vector<double>>;
  using Pivots =
      std::conditional_t<kFixed, std::array<int, static_cast<size_t>(N)>, std::vector<int>>;
  int n_ = N;
  Values a_{};
  Pivots piv_{};
};

}  // namespace ermcsi::detail
