#include "sim/fast_serial_vector.h"

#include <nvector/nvector_serial.h>

#include <cmath>
#include <vector>

// Each kernel mirrors the case analysis of SUNDIALS' nvector_serial.c (fused operations enabled),
// so that every result is bit-for-bit the one the library would compute; only the code generation
// differs. tests/sim/test_fast_serial_vector.cpp checks that equality on random vectors.

// The element-wise loops also get an AVX2 clone, picked at load time by the CPU (GCC function
// multi-versioning): element-wise arithmetic is the same in any vector width, and without an
// "fma" target no multiply-add is fused, so the results stay bit-identical.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ERMCSI_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ERMCSI_VECTOR_CLONES
#endif

namespace ermcsi {
namespace {

inline sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
inline double* dat(N_Vector v) { return NV_DATA_S(v); }

ERMCSI_VECTOR_CLONES
void axpy(double a, const double* x, double* y, sunindextype n) {
  if (a == 1.0) {
    for (sunindextype i = 0; i < n; ++i) y[i] += x[i];
  } else if (a == -1.0) {
    for (sunindextype i = 0; i < n; ++i) y[i] -= x[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) y[i] += a * x[i];
  }
}

// z = a x + b y on raw arrays, with the special cases of N_VLinearSum_Serial.
ERMCSI_VECTOR_CLONES
void linear_sum(double a, const double* x, double b, const double* y, double* z, sunindextype n) {
  if (b == 1.0 && z == y) return axpy(a, x, z, n);
  if (a == 1.0 && z == x) return axpy(b, y, z, n);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) z[i] = x[i] + y[i];
    return;
  }
  bool test;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {
    const double* v1 = test ? y : x;
    const double* v2 = test ? x : y;
    for (sunindextype i = 0; i < n; ++i) z[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1.0)) || b == 1.0) {
    const double c = test ? b : a;
    const double* v1 = test ? y : x;
    const double* v2 = test ? x : y;
    for (sunindextype i = 0; i < n; ++i) z[i] = (c * v1[i]) + v2[i];
    return;
  }
  if ((test = (a == -1.0)) || b == -1.0) {
    const double c = test ? b : a;
    const double* v1 = test ? y : x;
    const double* v2 = test ? x : y;
    for (sunindextype i = 0; i < n; ++i) z[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) z[i] = a * (x[i] + y[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) z[i] = a * (x[i] - y[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) z[i] = (a * x[i]) + (b * y[i]);
}

ERMCSI_VECTOR_CLONES
void scale(double c, const double* x, double* z, sunindextype n) {
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) z[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) z[i] = x[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) z[i] = -x[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) z[i] = c * x[i];
  }
}

double wsqrsum(const double* x, const double* w, sunindextype n) {
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = x[i] * w[i];
    sum += p * p;
  }
  return sum;
}

double wsqrsum_mask(const double* x, const double* w, const double* id, sunindextype n) {
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (id[i] > 0.0) {
      const double p = x[i] * w[i];
      sum += p * p;
    }
  return sum;
}

// z = Σ c_i X_i with the in-place cases of N_VLinearCombination_Serial: term by term, each a
// vectorisable sweep over the elements.
ERMCSI_VECTOR_CLONES
void linear_combination(int nvec, const double* c, const double* const* X, double* z,
                        sunindextype n) {
  if (nvec == 1) return scale(c[0], X[0], z, n);
  if (nvec == 2) return linear_sum(c[0], X[0], c[1], X[1], z, n);
  if (X[0] == z) {
    if (c[0] != 1.0)
      for (sunindextype j = 0; j < n; ++j) z[j] *= c[0];
  } else {
    const double* x0 = X[0];
    for (sunindextype j = 0; j < n; ++j) z[j] = c[0] * x0[j];
  }
  for (int i = 1; i < nvec; ++i) {
    const double ci = c[i];
    const double* xi = X[i];
    for (sunindextype j = 0; j < n; ++j) z[j] += ci * xi[j];
  }
}

// --- standard operations -------------------------------------------------------------------

void op_linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  linear_sum(a, dat(x), b, dat(y), dat(z), len(x));
}
void op_const(double c, N_Vector z) {
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(z); i < n; ++i) zd[i] = c;
}
void op_prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = dat(x), *yd = dat(y);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}
void op_div(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = dat(x), *yd = dat(y);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}
void op_scale(double c, N_Vector x, N_Vector z) { scale(c, dat(x), dat(z), len(x)); }
void op_abs(N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = std::fabs(xd[i]);
}
void op_inv(N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}
void op_add_const(N_Vector x, double b, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = xd[i] + b;
}
double op_dot(N_Vector x, N_Vector y) {
  const double *xd = dat(x), *yd = dat(y);
  double sum = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}
double op_max_norm(N_Vector x) {
  const double* xd = dat(x);
  double m = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i)
    if (std::fabs(xd[i]) > m) m = std::fabs(xd[i]);
  return m;
}
double op_wsqrsum(N_Vector x, N_Vector w) { return wsqrsum(dat(x), dat(w), len(x)); }
double op_wsqrsum_mask(N_Vector x, N_Vector w, N_Vector id) {
  return wsqrsum_mask(dat(x), dat(w), dat(id), len(x));
}
double op_wrms(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(dat(x), dat(w), len(x)) / static_cast<double>(len(x)));
}
double op_wrms_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wsqrsum_mask(dat(x), dat(w), dat(id), len(x)) / static_cast<double>(len(x)));
}
double op_min(N_Vector x) {
  const double* xd = dat(x);
  double m = xd[0];
  for (sunindextype i = 1, n = len(x); i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}
double op_wl2(N_Vector x, N_Vector w) { return std::sqrt(wsqrsum(dat(x), dat(w), len(x))); }
double op_l1(N_Vector x) {
  const double* xd = dat(x);
  double sum = 0.0;
  for (sunindextype i = 0, n = len(x); i < n; ++i) sum += std::fabs(xd[i]);
  return sum;
}
void op_compare(double c, N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  for (sunindextype i = 0, n = len(x); i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}
booleantype op_inv_test(N_Vector x, N_Vector z) {
  const double* xd = dat(x);
  double* zd = dat(z);
  booleantype ok = SUNTRUE;
  for (sunindextype i = 0, n = len(x); i < n; ++i) {
    if (xd[i] == 0.0)
      ok = SUNFALSE;
    else
      zd[i] = 1.0 / xd[i];
  }
  return ok;
}
booleantype op_constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const double *cd = dat(c), *xd = dat(x);
  double* md = dat(m);
  bool violated = false;
  for (sunindextype i = 0, n = len(x); i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    if ((std::fabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
        (std::fabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0)) {
      md[i] = 1.0;
      violated = true;
    }
  }
  return violated ? SUNFALSE : SUNTRUE;
}
double op_min_quotient(N_Vector num, N_Vector den) {
  const double *nd = dat(num), *dd = dat(den);
  bool first = true;
  double m = BIG_REAL;
  for (sunindextype i = 0, n = len(num); i < n; ++i) {
    if (dd[i] == 0.0) continue;
    const double q = nd[i] / dd[i];
    if (first) {
      m = q;
      first = false;
    } else if (q < m) {
      m = q;
    }
  }
  return m;
}

// --- fused and vector-array operations ---------------------------------------------------------

// Small fixed-capacity gather of data pointers: CVODE's arrays hold at most q_max + 2 vectors
// (BDF order 5), far below this bound; larger calls take the heap path.
class Pointers {
 public:
  Pointers(int n, N_Vector* v) {
    if (n > kInline) heap_.resize(static_cast<size_t>(n));
    double** p = data();
    for (int i = 0; i < n; ++i) p[i] = dat(v[i]);
  }
  // Element j of each of the n arrays X[i].
  Pointers(int n, N_Vector** X, int j) {
    if (n > kInline) heap_.resize(static_cast<size_t>(n));
    double** p = data();
    for (int i = 0; i < n; ++i) p[i] = dat(X[i][j]);
  }
  double** data() { return heap_.empty() ? inline_ : heap_.data(); }

 private:
  static constexpr int kInline = 16;
  double* inline_[kInline] = {};
  std::vector<double*> heap_;
};

int op_linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  Pointers x(nvec, X);
  linear_combination(nvec, c, x.data(), dat(z), len(z));
  return 0;
}

ERMCSI_VECTOR_CLONES
int op_scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const sunindextype n = len(x);
  const double* xd = dat(x);
  if (nvec == 1) {
    linear_sum(a[0], xd, 1.0, dat(Y[0]), dat(Z[0]), n);
    return 0;
  }
  for (int i = 0; i < nvec; ++i) {
    const double* yd = dat(Y[i]);
    double* zd = dat(Z[i]);
    if (Y == Z) {
      for (sunindextype j = 0; j < n; ++j) zd[j] += a[i] * xd[j];
    } else {
      for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
    }
  }
  return 0;
}

int op_dot_multi(int nvec, N_Vector x, N_Vector* Y, double* dots) {
  if (nvec < 1) return -1;
  const sunindextype n = len(x);
  const double* xd = dat(x);
  for (int i = 0; i < nvec; ++i) {
    const double* yd = dat(Y[i]);
    double s = 0.0;
    for (sunindextype j = 0; j < n; ++j) s += xd[j] * yd[j];
    dots[i] = s;
  }
  return 0;
}

int op_linear_sum_array(int nvec, double a, N_Vector* X, double b, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  const sunindextype n = len(Z[0]);
  // The array form dispatches on (a, b) exactly like the single-vector form, vector by vector.
  for (int i = 0; i < nvec; ++i) linear_sum(a, dat(X[i]), b, dat(Y[i]), dat(Z[i]), n);
  return 0;
}

int op_scale_array(int nvec, double* c, N_Vector* X, N_Vector* Z) {
  if (nvec < 1) return -1;
  const sunindextype n = len(Z[0]);
  if (nvec == 1) {
    scale(c[0], dat(X[0]), dat(Z[0]), n);
    return 0;
  }
  for (int i = 0; i < nvec; ++i) {
    const double* xd = dat(X[i]);
    double* zd = dat(Z[i]);
    if (X == Z) {
      for (sunindextype j = 0; j < n; ++j) zd[j] *= c[i];
    } else {
      for (sunindextype j = 0; j < n; ++j) zd[j] = c[i] * xd[j];
    }
  }
  return 0;
}

int op_const_array(int nvec, double c, N_Vector* Z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) op_const(c, Z[i]);
  return 0;
}

int op_wrms_array(int nvec, N_Vector* X, N_Vector* W, double* nrm) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) nrm[i] = op_wrms(X[i], W[i]);
  return 0;
}

int op_wrms_mask_array(int nvec, N_Vector* X, N_Vector* W, N_Vector id, double* nrm) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) nrm[i] = op_wrms_mask(X[i], W[i], id);
  return 0;
}

// In the two array forms below SUNDIALS picks in-place or out-of-place loops by comparing array
// pointers; both give the same values (z = c·x + y and z += c·x round identically), so only the
// dispatch on the number of terms, which does change the arithmetic, is mirrored.
int op_scale_add_multi_array(int nvec, int nsum, double* a, N_Vector* X, N_Vector** Y,
                             N_Vector** Z) {
  if (nvec < 1 || nsum < 1) return -1;
  const sunindextype n = len(X[0]);
  for (int i = 0; i < nvec; ++i) {
    const double* xd = dat(X[i]);
    for (int j = 0; j < nsum; ++j) {
      if (nsum == 1) {
        linear_sum(a[0], xd, 1.0, dat(Y[0][i]), dat(Z[0][i]), n);
        continue;
      }
      const double* yd = dat(Y[j][i]);
      double* zd = dat(Z[j][i]);
      for (sunindextype k = 0; k < n; ++k) zd[k] = a[j] * xd[k] + yd[k];
    }
  }
  return 0;
}

int op_linear_combination_array(int nvec, int nsum, double* c, N_Vector** X, N_Vector* Z) {
  if (nvec < 1 || nsum < 1) return -1;
  const sunindextype n = len(Z[0]);
  for (int j = 0; j < nvec; ++j) {
    Pointers column(nsum, X, j);
    linear_combination(nsum, c, column.data(), dat(Z[j]), n);
  }
  return 0;
}

}  // namespace

void install_fast_serial_ops(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = op_linear_sum;
  o->nvconst = op_const;
  o->nvprod = op_prod;
  o->nvdiv = op_div;
  o->nvscale = op_scale;
  o->nvabs = op_abs;
  o->nvinv = op_inv;
  o->nvaddconst = op_add_const;
  o->nvdotprod = op_dot;
  o->nvmaxnorm = op_max_norm;
  o->nvwrmsnorm = op_wrms;
  o->nvwrmsnormmask = op_wrms_mask;
  o->nvmin = op_min;
  o->nvwl2norm = op_wl2;
  o->nvl1norm = op_l1;
  o->nvcompare = op_compare;
  o->nvinvtest = op_inv_test;
  o->nvconstrmask = op_constr_mask;
  o->nvminquotient = op_min_quotient;
  o->nvlinearcombination = op_linear_combination;
  o->nvscaleaddmulti = op_scale_add_multi;
  o->nvdotprodmulti = op_dot_multi;
  o->nvlinearsumvectorarray = op_linear_sum_array;
  o->nvscalevectorarray = op_scale_array;
  o->nvconstvectorarray = op_const_array;
  o->nvwrmsnormvectorarray = op_wrms_array;
  o->nvwrmsnormmaskvectorarray = op_wrms_mask_array;
  o->nvscaleaddmultivectorarray = op_scale_add_multi_array;
  o->nvlinearcombinationvectorarray = op_linear_combination_array;
  o->nvdotprodlocal = op_dot;
  o->nvmaxnormlocal = op_max_norm;
  o->nvminlocal = op_min;
  o->nvl1normlocal = op_l1;
  o->nvinvtestlocal = op_inv_test;
  o->nvconstrmasklocal = op_constr_mask;
  o->nvminquotientlocal = op_min_quotient;
  o->nvwsqrsumlocal = op_wsqrsum;
  o->nvwsqrsummasklocal = op_wsqrsum_mask;
  o->nvdotprodmultilocal = op_dot_multi;
}

}  // namespace ermcsi
