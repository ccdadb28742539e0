#include "sim/eigen_linear_solver.h"

#include <nvector/nvector_serial.h>

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>

#include "sim/small_lu.h"

namespace ermcsi {
namespace {

// --- the matrix ---------------------------------------------------------------------------------

// A fresh identity for every Jacobian handed out for writing, so that a solver can tell a new J
// (whose sparsity it must re-examine) from the saved one CVODE reuses across setups.
std::atomic<unsigned long> g_next_jacobian_id{1};

// M = scale·J + shift·I with J shared between copies (CVODE's saved Jacobian and its working
// matrix): copying is a pointer copy, and J is only duplicated when written while shared.
struct MatContent {
  int n = 0;
  std::shared_ptr<Eigen::MatrixXd> J;
  double scale = 1.0, shift = 0.0;
  unsigned long jacobian_id = 0;  // changes whenever J may have been rewritten
};

// Entries of M read straight from J's storage (no shared_ptr dereference per entry).
struct MatView {
  const double* J;
  int n;
  double scale, shift;
  explicit MatView(const MatContent& m) : J(m.J->data()), n(m.n), scale(m.scale), shift(m.shift) {}
  double operator()(int i, int j) const {
    return scale * J[static_cast<size_t>(j) * static_cast<size_t>(n) + static_cast<size_t>(i)] +
           (i == j ? shift : 0.0);
  }
};

MatContent* mat(SUNMatrix A) { return static_cast<MatContent*>(A->content); }

SUNMatrix_ID mat_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }
void mat_destroy(SUNMatrix A) {
  if (!A) return;
  delete mat(A);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}
SUNMatrix mat_clone(SUNMatrix A) { return make_eigen_matrix(mat(A)->n, A->sunctx); }
int mat_zero(SUNMatrix A) {  // M = 0 without touching J, which the next writer replaces
  mat(A)->scale = 0.0;
  mat(A)->shift = 0.0;
  return 0;
}
int mat_copy(SUNMatrix A, SUNMatrix B) {  // B = A
  *mat(B) = *mat(A);
  return 0;
}
int mat_scaleaddi(double c, SUNMatrix A) {  // A = cA + I
  mat(A)->scale *= c;
  mat(A)->shift = c * mat(A)->shift + 1.0;
  return 0;
}
int mat_space(SUNMatrix A, long* lrw, long* liw) {
  *lrw = static_cast<long>(mat(A)->n) * mat(A)->n;
  *liw = 2;
  return 0;
}

// --- the linear solvers -------------------------------------------------------------------------

// One factorisation of M and solves with it. setup returns 0 or the 1-based index of the first
// zero or non-finite pivot.
class Factorization {
 public:
  virtual ~Factorization() = default;
  virtual long setup(const MatContent& M) = 0;
  virtual void solve(double* x, const double* b) = 0;
};

// The whole matrix with Eigen's LU (the reference path, and the one without gain filters).
class DenseLu final : public Factorization {
 public:
  explicit DenseLu(int n) : full_(Eigen::MatrixXd::Zero(n, n)) {}
  long setup(const MatContent& M) override {
    const MatView v(M);
    const int n = M.n;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) full_(i, j) = v(i, j);
    lu_.compute(full_);
    // PartialPivLU does not report singularity; a zero pivot shows on the diagonal of U.
    const auto& lu = lu_.matrixLU();
    for (Eigen::Index i = 0; i < lu.rows(); ++i)
      if (!(std::abs(lu(i, i)) > 0.0) || !std::isfinite(lu(i, i))) return static_cast<long>(i) + 1;
    return 0;
  }
  void solve(double* x, const double* b) override {
    const Eigen::Index n = full_.rows();
    Eigen::Map<Eigen::VectorXd>(x, n) = lu_.solve(Eigen::Map<const Eigen::VectorXd>(b, n));
  }

 private:
  Eigen::MatrixXd full_;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

// Inverse of the b x b diagonal block of M at (at, at), row-major into d; false if singular.
// Orders 1 and 2 (every paper filter) in closed form, larger ones by a full-pivoting LU.
bool invert_block(const MatView& M, int at, int b, double* d) {
  if (b == 1) {
    const double m = M(at, at);
    d[0] = 1.0 / m;
    return m != 0.0 && std::isfinite(d[0]);
  }
  if (b == 2) {
    const double a = M(at, at), bb = M(at, at + 1), cc = M(at + 1, at), dd = M(at + 1, at + 1);
    const double det = a * dd - bb * cc;
    if (!(det != 0.0) || !std::isfinite(det)) return false;
    d[0] = dd / det;
    d[1] = -bb / det;
    d[2] = -cc / det;
    d[3] = a / det;
    return std::isfinite(d[0]) && std::isfinite(d[1]) && std::isfinite(d[2]) && std::isfinite(d[3]);
  }
  Eigen::MatrixXd D(b, b);
  for (int r = 0; r < b; ++r)
    for (int q = 0; q < b; ++q) D(r, q) = M(at + r, at + q);
  const Eigen::FullPivLU<Eigen::MatrixXd> f(D);
  if (!f.isInvertible()) return false;
  const Eigen::MatrixXd Di = f.inverse();
  for (int r = 0; r < b; ++r)
    for (int q = 0; q < b; ++q) d[r * b + q] = Di(r, q);
  return Di.allFinite();
}

// A run of consecutive M22 diagonal blocks of one size (the paper's filters come as 2m·mn
// first-order blocks, then as many second-order ones).
struct BlockRun {
  int size = 0, count = 0;
  int dinv_offset = 0;  // start of the run's first inverse in dinv
};

// x (nz entries) := M22⁻¹ x, run by run, in plain loops for the same reason as SmallLu (the
// blocks are 1 x 1 to 3 x 3); a run of 1 x 1 blocks is one element-wise product.
void apply_dinv(const std::vector<BlockRun>& runs, const double* dinv, double* x, double* tmp) {
  for (const BlockRun& run : runs) {
    const double* d = dinv + run.dinv_offset;
    const int b = run.size;
    if (b == 1) {
      for (int i = 0; i < run.count; ++i) x[i] *= d[i];
      x += run.count;
    } else if (b == 2) {
      for (int i = 0; i < run.count; ++i, x += 2, d += 4) {
        const double x0 = x[0], x1 = x[1];
        x[0] = d[0] * x0 + d[1] * x1;
        x[1] = d[2] * x0 + d[3] * x1;
      }
    } else {
      for (int i = 0; i < run.count; ++i, x += b, d += b * b) {
        for (int r = 0; r < b; ++r) {
          double acc = 0.0;
          for (int q = 0; q < b; ++q) acc += d[r * b + q] * x[q];
          tmp[r] = acc;
        }
        for (int r = 0; r < b; ++r) x[r] = tmp[r];
      }
    }
  }
}

// The Schur complement on the adaptive-gain filter block (see the header). Which core rows the
// filters feed (M12) and which core columns each filter block reads (M21) is looked up only when
// CVODE hands over a new Jacobian (about one setup in six), as the union of every nonzero seen
// so far: an entry the union adds is an exact zero of the current matrix and changes no sum, so
// the results are those of the current pattern. N1 > 0 fixes the core size at compile time.
template <int N1>
class SchurComplement final : public Factorization {
 public:
  SchurComplement(int n, int split, std::vector<int> blocks);
  long setup(const MatContent& M) override;
  void solve(double* x, const double* b) override;

 private:
  int core() const {
    if constexpr (N1 > 0) return N1;
    return n1_;
  }
  void update_pattern(const MatView& M);
  void rebuild_lists();
  void rebuild_pairs();
  void subtract_w(const double* x1, double* x2) const;
  long invert_blocks(const MatView& M);
  void build_w(const MatView& M);
  void build_s(const MatView& M);

  int n_ = 0, n1_ = 0, nz_ = 0;
  std::vector<int> blocks_;
  std::vector<int> block_start_;  // first M22 row of block k
  std::vector<int> row_block_;    // block of each M22 row
  std::vector<double> dinv_;      // inverses of the M22 diagonal blocks, row-major
  std::vector<int> dinv_offset_;  // start of block k in dinv_
  std::vector<BlockRun> runs_;    // the blocks as runs of one size
  unsigned long jacobian_id_ = 0;
  std::vector<unsigned char> m21_seen_;             // blocks x n1: block k has read core column j
  std::vector<unsigned char> m12_seen_;             // n1: core row r has had a filter entry
  std::vector<int> coupled_rows_;                   // the rows m12_seen_ marks, ascending
  std::vector<int> block_cols_start_, block_cols_;  // per block, the core columns it reads
  // W = M22⁻¹ M21 by rows, sparse: a gain filter's rows depend on a few core states only (its
  // y_E and x entries), so W has a handful of entries per row, not n1 (at m = 7, 196 x 42 dense
  // against ~4 per row).
  std::vector<int> w_start_, w_col_;
  std::vector<double> w_val_;
  // The same W for the solve, two rows at a time (rows 2p and 2p + 1 over the union of their
  // columns, a column one row lacks padded with an exact zero), interleaved: one product gives
  // both rows. pair_src_ is the w_val_ entry of each value, or -1 for padding.
  std::vector<int> pair_start_, pair_col_, pair_src_;
  std::vector<double> pair_val_;
  std::vector<double> m12_;    // the coupled rows of M12, row-major, |coupled_rows_| x nz
  std::vector<double> s_row_;  // scratch: one coupled row of M12 W
  std::vector<double> tmp_;    // scratch: one block's worth, for apply_dinv
  detail::SmallLu<N1> S_;
};

template <int N1>
SchurComplement<N1>::SchurComplement(int n, int split, std::vector<int> blocks)
    : n_(n), n1_(split), nz_(n - split), blocks_(std::move(blocks)) {
  int size = 0, maxb = 1, row = 0;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const int b = blocks_[k];
    block_start_.push_back(row);
    dinv_offset_.push_back(size);
    size += b * b;
    maxb = std::max(maxb, b);
    for (int r = 0; r < b; ++r) row_block_.push_back(static_cast<int>(k));
    row += b;
    if (runs_.empty() || runs_.back().size != b) runs_.push_back({b, 0, dinv_offset_.back()});
    ++runs_.back().count;
  }
  const size_t n1 = static_cast<size_t>(split), nz = static_cast<size_t>(nz_);
  dinv_.assign(static_cast<size_t>(size), 0.0);
  tmp_.assign(static_cast<size_t>(maxb), 0.0);
  s_row_.assign(n1, 0.0);
  m21_seen_.assign(blocks_.size() * n1, 0);
  m12_seen_.assign(n1, 0);
  m12_.assign(n1 * nz, 0.0);
  // Capacity for the densest pattern, so that no setup allocates.
  coupled_rows_.reserve(n1);
  block_cols_start_.reserve(blocks_.size() + 1);
  block_cols_.reserve(blocks_.size() * n1);
  w_start_.reserve(nz + 1);
  w_col_.reserve(nz * n1);
  w_val_.reserve(nz * n1);
  pair_start_.reserve(nz / 2 + 1);
  pair_col_.reserve(nz * n1);
  pair_src_.reserve(2 * nz * n1);
  pair_val_.reserve(2 * nz * n1);
  S_.resize(split);
  rebuild_lists();
}

// Marks the nonzeros of M12 and M21 in J (M = scale·J + shift·I there: a zero of J is a zero of
// M) and rebuilds the index lists if the union grew.
template <int N1>
void SchurComplement<N1>::update_pattern(const MatView& M) {
  const int n1 = core(), nz = nz_;
  const size_t n = static_cast<size_t>(n_);
  bool grown = false;
  for (int j = 0; j < n1; ++j) {
    const double* col = M.J + static_cast<size_t>(j) * n + static_cast<size_t>(n1);
    for (int i = 0; i < nz; ++i)
      if (col[i] != 0.0) {
        unsigned char& seen =
            m21_seen_[static_cast<size_t>(row_block_[static_cast<size_t>(i)] * n1 + j)];
        grown = grown || !seen;
        seen = 1;
      }
  }
  for (int r = 0; r < n1; ++r) {
    if (m12_seen_[static_cast<size_t>(r)]) continue;
    for (int j = 0; j < nz; ++j)
      if (M.J[static_cast<size_t>(n1 + j) * n + static_cast<size_t>(r)] != 0.0) {
        m12_seen_[static_cast<size_t>(r)] = 1;
        grown = true;
        break;
      }
  }
  if (grown) rebuild_lists();
}

template <int N1>
void SchurComplement<N1>::rebuild_lists() {
  const int n1 = core();
  coupled_rows_.clear();
  for (int r = 0; r < n1; ++r)
    if (m12_seen_[static_cast<size_t>(r)]) coupled_rows_.push_back(r);
  block_cols_start_.assign(1, 0);
  block_cols_.clear();
  w_start_.assign(1, 0);
  w_col_.clear();
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const size_t first = block_cols_.size();
    for (int j = 0; j < n1; ++j)
      if (m21_seen_[k * static_cast<size_t>(n1) + static_cast<size_t>(j)]) block_cols_.push_back(j);
    block_cols_start_.push_back(static_cast<int>(block_cols_.size()));
    for (int r = 0; r < blocks_[k]; ++r) {
      w_col_.insert(w_col_.end(), block_cols_.begin() + static_cast<std::ptrdiff_t>(first),
                    block_cols_.end());
      w_start_.push_back(static_cast<int>(w_col_.size()));
    }
  }
  w_val_.assign(w_col_.size(), 0.0);
  rebuild_pairs();
}

// Merges the column lists of rows 2p and 2p + 1 of W (both ascending) into pair p.
template <int N1>
void SchurComplement<N1>::rebuild_pairs() {
  pair_start_.assign(1, 0);
  pair_col_.clear();
  pair_src_.clear();
  for (int p = 0; p < nz_ / 2; ++p) {
    int e0 = w_start_[static_cast<size_t>(2 * p)], e1 = w_start_[static_cast<size_t>(2 * p + 1)];
    const int end0 = e1, end1 = w_start_[static_cast<size_t>(2 * p + 2)];
    while (e0 < end0 || e1 < end1) {
      const int c0 = e0 < end0 ? w_col_[static_cast<size_t>(e0)] : n_;
      const int c1 = e1 < end1 ? w_col_[static_cast<size_t>(e1)] : n_;
      const int c = std::min(c0, c1);
      pair_col_.push_back(c);
      pair_src_.push_back(c0 == c ? e0++ : -1);
      pair_src_.push_back(c1 == c ? e1++ : -1);
    }
    pair_start_.push_back(static_cast<int>(pair_col_.size()));
  }
  pair_val_.assign(pair_src_.size(), 0.0);
}

template <int N1>
long SchurComplement<N1>::invert_blocks(const MatView& M) {
  const int n1 = core();
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const int at = n1 + block_start_[k];
    if (!invert_block(M, at, blocks_[k], dinv_.data() + dinv_offset_[k])) return at + 1;
  }
  return 0;
}

// W = M22⁻¹ M21 on the pattern, block by block.
template <int N1>
void SchurComplement<N1>::build_w(const MatView& M) {
  const int n1 = core();
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const int b = blocks_[k], row0 = n1 + block_start_[k];
    const double* d = dinv_.data() + dinv_offset_[k];
    const int* cols = block_cols_.data() + block_cols_start_[k];
    const int ncols = block_cols_start_[k + 1] - block_cols_start_[k];
    for (int r = 0; r < b; ++r) {
      double* w = w_val_.data() + w_start_[static_cast<size_t>(block_start_[k] + r)];
      for (int c = 0; c < ncols; ++c) {
        double acc = 0.0;
        for (int q = 0; q < b; ++q) acc += d[r * b + q] * M(row0 + q, cols[c]);
        w[c] = acc;
      }
    }
  }
}

// S = M11 − M12 W, where only the coupled rows of M11 change.
template <int N1>
void SchurComplement<N1>::build_s(const MatView& M) {
  const int n1 = core(), nz = nz_;
  const size_t nr = coupled_rows_.size();
  for (size_t k = 0; k < nr; ++k) {
    double* row = m12_.data() + k * static_cast<size_t>(nz);
    for (int j = 0; j < nz; ++j) row[j] = M(coupled_rows_[k], n1 + j);
  }
  for (int j = 0; j < n1; ++j) {
    double* col = S_.col(j);
    for (int i = 0; i < n1; ++i) col[i] = M(i, j);
  }
  double* s = s_row_.data();
  for (size_t k = 0; k < nr; ++k) {
    std::fill(s, s + n1, 0.0);
    const double* row = m12_.data() + k * static_cast<size_t>(nz);
    for (int q = 0; q < nz; ++q) {
      const double m = row[q];
      if (m == 0.0) continue;
      for (int e = w_start_[static_cast<size_t>(q)]; e < w_start_[static_cast<size_t>(q) + 1]; ++e)
        s[w_col_[static_cast<size_t>(e)]] += m * w_val_[static_cast<size_t>(e)];
    }
    const int r = coupled_rows_[k];
    for (int j = 0; j < n1; ++j) S_.at(r, j) -= s[j];
  }
}

template <int N1>
long SchurComplement<N1>::setup(const MatContent& content) {
  const MatView M(content);
  if (content.jacobian_id != jacobian_id_) {
    update_pattern(M);
    jacobian_id_ = content.jacobian_id;
  }
  if (const long bad = invert_blocks(M)) return bad;
  build_w(M);
  for (size_t e = 0; e < pair_src_.size(); ++e)
    pair_val_[e] = pair_src_[e] >= 0 ? w_val_[static_cast<size_t>(pair_src_[e])] : 0.0;
  build_s(M);
  return S_.factor();
}

// x2' = M22⁻¹ b2, x1 = S⁻¹ (b1 − M12 x2'), x2 = x2' − W x1.
template <int N1>
void SchurComplement<N1>::solve(double* x, const double* b) {
  const int n1 = core(), nz = nz_;
  if (x != b) std::copy(b, b + n_, x);
  double* x1 = x;
  double* x2 = x + n1;
  apply_dinv(runs_, dinv_.data(), x2, tmp_.data());
  for (size_t k = 0; k < coupled_rows_.size(); ++k) {
    const double* row = m12_.data() + k * static_cast<size_t>(nz);
    double acc = 0.0;
    for (int j = 0; j < nz; ++j) acc += row[j] * x2[j];
    x1[coupled_rows_[k]] -= acc;
  }
  S_.solve(x1);
  subtract_w(x1, x2);
}

// x2 −= W x1. Each row's products are subtracted in ascending column order in both forms (the
// padding subtracts exact zeros), so pairs and single rows give the same values.
template <int N1>
void SchurComplement<N1>::subtract_w(const double* x1, double* x2) const {
  const int* col = pair_col_.data();
  const double* val = pair_val_.data();
  for (int p = 0; p < nz_ / 2; ++p) {
    const int begin = pair_start_[static_cast<size_t>(p)],
              end = pair_start_[static_cast<size_t>(p) + 1];
#if defined(__GNUC__)
    using Pair = double __attribute__((vector_size(16)));
    Pair acc = {x2[2 * p], x2[2 * p + 1]};
    for (int e = begin; e < end; ++e) {
      Pair w;
      std::memcpy(&w, val + 2 * e, sizeof w);
      acc -= w * x1[col[e]];
    }
    x2[2 * p] = acc[0];
    x2[2 * p + 1] = acc[1];
#else
    double a0 = x2[2 * p], a1 = x2[2 * p + 1];
    for (int e = begin; e < end; ++e) {
      const double xc = x1[col[e]];
      a0 -= val[2 * e] * xc;
      a1 -= val[2 * e + 1] * xc;
    }
    x2[2 * p] = a0;
    x2[2 * p + 1] = a1;
#endif
  }
  if (nz_ % 2 == 1) {  // the last row alone
    const int i = nz_ - 1;
    double xi = x2[i];
    for (int e = w_start_[static_cast<size_t>(i)]; e < w_start_[static_cast<size_t>(i) + 1]; ++e)
      xi -= w_val_[static_cast<size_t>(e)] * x1[w_col_[static_cast<size_t>(e)]];
    x2[i] = xi;
  }
}

// The core sizes of the paper's two-joint loops (8, 10 and 12 states: arm, reference model and
// 0, m or 2m error-filter states) get a compile-time size; other sizes the run-time one.
std::unique_ptr<Factorization> make_factorization(int n, int split, std::vector<int> blocks,
                                                  bool fixed_size) {
  if (split >= n) return std::make_unique<DenseLu>(n);
  if (fixed_size) {
    switch (split) {
      case 8:
        return std::make_unique<SchurComplement<8>>(n, split, std::move(blocks));
      case 10:
        return std::make_unique<SchurComplement<10>>(n, split, std::move(blocks));
      case 12:
        return std::make_unique<SchurComplement<12>>(n, split, std::move(blocks));
      default:
        break;
    }
  }
  return std::make_unique<SchurComplement<0>>(n, split, std::move(blocks));
}

struct LsContent {
  int n = 0;
  long last_flag = 0;
  std::unique_ptr<Factorization> f;
};

LsContent* ls(SUNLinearSolver S) { return static_cast<LsContent*>(S->content); }

SUNLinearSolver_Type ls_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID ls_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int ls_initialize(SUNLinearSolver) { return 0; }
sunindextype ls_lastflag(SUNLinearSolver S) { return ls(S)->last_flag; }
int ls_space(SUNLinearSolver S, long* lrw, long* liw) {
  *lrw = static_cast<long>(ls(S)->n) * ls(S)->n;
  *liw = ls(S)->n;
  return 0;
}
int ls_free(SUNLinearSolver S) {
  if (!S) return 0;
  delete ls(S);
  S->content = nullptr;
  SUNLinSolFreeEmpty(S);
  return 0;
}

// CVODE treats a positive return from setup as recoverable (it retries with a smaller step).
int ls_setup(SUNLinearSolver LS, SUNMatrix A) {
  LsContent& c = *ls(LS);
  c.last_flag = c.f->setup(*mat(A));
  return c.last_flag == 0 ? 0 : 1;
}

int ls_solve(SUNLinearSolver LS, SUNMatrix, N_Vector x, N_Vector b, double) {
  ls(LS)->f->solve(N_VGetArrayPointer(x), N_VGetArrayPointer(b));
  return 0;
}

}  // namespace

SUNMatrix make_eigen_matrix(int n, SUNContext ctx) {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  if (!A) return nullptr;
  A->content = new MatContent{n, std::make_shared<Eigen::MatrixXd>(Eigen::MatrixXd::Zero(n, n)),
                              1.0, 0.0, 0};
  A->ops->getid = mat_id;
  A->ops->clone = mat_clone;
  A->ops->destroy = mat_destroy;
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scaleaddi;
  A->ops->space = mat_space;
  return A;
}

double* eigen_matrix_jacobian_storage(SUNMatrix A) {
  MatContent& m = *mat(A);
  if (m.J.use_count() > 1) m.J = std::make_shared<Eigen::MatrixXd>(m.n, m.n);
  m.scale = 1.0;
  m.shift = 0.0;
  m.jacobian_id = g_next_jacobian_id.fetch_add(1, std::memory_order_relaxed);
  return m.J->data();
}

SUNLinearSolver make_eigen_linear_solver(int n, int split, std::vector<int> blocks, SUNContext ctx,
                                         bool fixed_size) {
  if (n < 1 || split < 1) return nullptr;
  if (split < n) {
    int sum = 0;
    for (int b : blocks) {
      if (b < 1) return nullptr;
      sum += b;
    }
    if (sum != n - split) return nullptr;
  }
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* c = new LsContent;
  c->n = n;
  c->f = make_factorization(n, split, std::move(blocks), fixed_size);
  S->content = c;
  S->ops->gettype = ls_type;
  S->ops->getid = ls_id;
  S->ops->initialize = ls_initialize;
  S->ops->setup = ls_setup;
  S->ops->solve = ls_solve;
  S->ops->lastflag = ls_lastflag;
  S->ops->space = ls_space;
  S->ops->free = ls_free;
  return S;
}

}  // namespace ermcsi
