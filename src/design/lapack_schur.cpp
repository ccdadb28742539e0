#include "lapack_schur.h"

#include <fmt/format.h>

#include <algorithm>
#include <vector>

namespace ermcsi::lapack {

#ifdef ERMCSI_HAVE_LAPACK

// The three Fortran routines are declared here rather than through LAPACKE: LAPACKE would add a
// package (liblapacke-dev) for three prototypes, and its high-level calls allocate workspace on
// every call. gfortran's ABI: every argument by reference, a hidden size_t length per CHARACTER
// argument appended at the end (gfortran >= 8).
extern "C" {
void dgehrd_(const int* n, const int* ilo, const int* ihi, double* a, const int* lda, double* tau,
             double* work, const int* lwork, int* info);
void dorghr_(const int* n, const int* ilo, const int* ihi, double* a, const int* lda,
             const double* tau, double* work, const int* lwork, int* info);
void dhseqr_(const char* job, const char* compz, const int* n, const int* ilo, const int* ihi,
             double* h, const int* ldh, double* wr, double* wi, double* z, const int* ldz,
             double* work, const int* lwork, int* info, std::size_t job_len,
             std::size_t compz_len);
}

bool available() { return true; }

// dgehrd + dorghr + dhseqr rather than dgees: the same algorithm without dgees' balancing pass
// and eigenvalue sorting logic, measured 1-8 % faster at n = 60 (reference LAPACK 3.11, ATLAS).
Status real_schur(const Eigen::MatrixXd& M, Eigen::MatrixXd* T, Eigen::MatrixXd* U) {
  const int n = static_cast<int>(M.rows());
  const int one = 1;
  int info = 0;
  *T = M;
  std::vector<double> tau(std::max(1, n - 1)), wr(n), wi(n);
  // One workspace for the three calls, sized by their queries (lwork = -1).
  double query[3] = {0.0, 0.0, 0.0};
  const int ask = -1;
  dgehrd_(&n, &one, &n, T->data(), &n, tau.data(), &query[0], &ask, &info);
  dorghr_(&n, &one, &n, T->data(), &n, tau.data(), &query[1], &ask, &info);
  dhseqr_("S", "V", &n, &one, &n, T->data(), &n, wr.data(), wi.data(), T->data(), &n, &query[2],
          &ask, &info, 1, 1);
  const int lwork = std::max({n, static_cast<int>(query[0]), static_cast<int>(query[1]),
                              static_cast<int>(query[2])});
  std::vector<double> work(lwork);
  dgehrd_(&n, &one, &n, T->data(), &n, tau.data(), work.data(), &lwork, &info);
  if (info != 0) return numerical_failure(fmt::format("dgehrd: INFO = {}", info));
  *U = *T;
  dorghr_(&n, &one, &n, U->data(), &n, tau.data(), work.data(), &lwork, &info);
  if (info != 0) return numerical_failure(fmt::format("dorghr: INFO = {}", info));
  // dgehrd leaves its reflectors below the subdiagonal; dhseqr wants a clean Hessenberg H.
  for (int j = 0; j + 2 < n; ++j) T->col(j).tail(n - j - 2).setZero();
  dhseqr_("S", "V", &n, &one, &n, T->data(), &n, wr.data(), wi.data(), U->data(), &n,
          work.data(), &lwork, &info, 1, 1);
  if (info > 0)
    return numerical_failure(fmt::format(
        "Lyapunov solve: the real Schur decomposition (LAPACK dhseqr) did not converge "
        "(INFO = {} of n = {})", info, n));
  if (info < 0) return numerical_failure(fmt::format("dhseqr: INFO = {}", info));
  return Status::Ok();
}

#else

bool available() { return false; }

Status real_schur(const Eigen::MatrixXd&, Eigen::MatrixXd*, Eigen::MatrixXd*) {
  return numerical_failure("real_schur: this build has no LAPACK");
}

#endif

}  // namespace ermcsi::lapack
