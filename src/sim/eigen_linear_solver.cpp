#include "sim/eigen_linear_solver.h"

#include <nvector/nvector_serial.h>

#include <Eigen/Dense>
#include <cmath>

namespace ermcsi {
namespace {

struct MatContent {
  Eigen::MatrixXd a;
};

MatContent* mat(SUNMatrix A) { return static_cast<MatContent*>(A->content); }

SUNMatrix_ID mat_id(SUNMatrix) { return SUNMATRIX_CUSTOM; }
void mat_destroy(SUNMatrix A) {
  if (!A) return;
  delete mat(A);
  A->content = nullptr;
  SUNMatFreeEmpty(A);
}
SUNMatrix mat_clone(SUNMatrix A) {
  return make_eigen_matrix(static_cast<int>(mat(A)->a.rows()), A->sunctx);
}
int mat_zero(SUNMatrix A) {
  mat(A)->a.setZero();
  return 0;
}
int mat_copy(SUNMatrix A, SUNMatrix B) {  // B = A
  mat(B)->a = mat(A)->a;
  return 0;
}
int mat_scaleaddi(double c, SUNMatrix A) {  // A = cA + I
  Eigen::MatrixXd& a = mat(A)->a;
  a *= c;
  a.diagonal().array() += 1.0;
  return 0;
}
int mat_space(SUNMatrix A, long* lrw, long* liw) {
  *lrw = static_cast<long>(mat(A)->a.size());
  *liw = 2;
  return 0;
}

struct LsContent {
  int n = 0, split = 0;
  std::vector<int> blocks;
  long last_flag = 0;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;       // whole matrix, or the Schur complement
  Eigen::MatrixXd dinv;                          // inverses of the M22 diagonal blocks (packed)
  Eigen::MatrixXd W;                             // M22⁻¹ M21, nz x n1
  Eigen::MatrixXd M12;                           // n1 x nz (copy: A may change before solve)
  Eigen::MatrixXd S;
  Eigen::VectorXd t2, r1;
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

// Apply the packed block-diagonal inverse of M22 to the columns of X (nz x c), in place.
void apply_dinv(const LsContent& c, Eigen::Ref<Eigen::MatrixXd> X) {
  int off = 0;
  for (int b : c.blocks) {
    if (b == 1) {
      X.row(off) *= c.dinv(off, 0);
    } else {
      X.middleRows(off, b) = c.dinv.block(off, 0, b, b) * X.middleRows(off, b);
    }
    off += b;
  }
}

int ls_setup(SUNLinearSolver LS, SUNMatrix A) {
  LsContent& c = *ls(LS);
  const Eigen::MatrixXd& M = mat(A)->a;
  if (c.split >= c.n) {
    c.lu.compute(M);
  } else {
    const int n1 = c.split, nz = c.n - c.split;
    int off = 0;
    for (int b : c.blocks) {
      const auto D = M.block(n1 + off, n1 + off, b, b);
      if (b == 1) {
        if (D(0, 0) == 0.0) return 1;
        c.dinv(off, 0) = 1.0 / D(0, 0);
      } else {
        c.dinv.block(off, 0, b, b) = D.inverse();
      }
      off += b;
    }
    c.W = M.block(n1, 0, nz, n1);
    apply_dinv(c, c.W);
    c.M12 = M.block(0, n1, n1, nz);
    c.S = M.topLeftCorner(n1, n1);
    c.S.noalias() -= c.M12 * c.W;
    c.lu.compute(c.S);
  }
  // PartialPivLU does not report singularity; a zero pivot shows as a non-finite determinant
  // factor. CVODE treats a positive return as recoverable (it retries with a smaller step).
  const auto& lu = c.lu.matrixLU();
  for (Eigen::Index i = 0; i < lu.rows(); ++i)
    if (!(std::abs(lu(i, i)) > 0.0) || !std::isfinite(lu(i, i))) {
      c.last_flag = static_cast<long>(i) + 1;
      return 1;
    }
  c.last_flag = 0;
  return 0;
}

int ls_solve(SUNLinearSolver LS, SUNMatrix, N_Vector x, N_Vector b, double) {
  LsContent& c = *ls(LS);
  Eigen::Map<Eigen::VectorXd> xv(N_VGetArrayPointer(x), c.n);
  Eigen::Map<const Eigen::VectorXd> bv(N_VGetArrayPointer(b), c.n);
  if (c.split >= c.n) {
    xv = c.lu.solve(bv);
    return 0;
  }
  const int n1 = c.split, nz = c.n - c.split;
  c.t2 = bv.tail(nz);
  apply_dinv(c, c.t2);
  c.r1 = bv.head(n1);
  c.r1.noalias() -= c.M12 * c.t2;
  xv.head(n1) = c.lu.solve(c.r1);
  xv.tail(nz) = c.t2;
  xv.tail(nz).noalias() -= c.W * xv.head(n1);
  return 0;
}

}  // namespace

SUNMatrix make_eigen_matrix(int n, SUNContext ctx) {
  SUNMatrix A = SUNMatNewEmpty(ctx);
  if (!A) return nullptr;
  A->content = new MatContent{Eigen::MatrixXd::Zero(n, n)};
  A->ops->getid = mat_id;
  A->ops->clone = mat_clone;
  A->ops->destroy = mat_destroy;
  A->ops->zero = mat_zero;
  A->ops->copy = mat_copy;
  A->ops->scaleaddi = mat_scaleaddi;
  A->ops->space = mat_space;
  return A;
}

double* eigen_matrix_data(SUNMatrix A) { return mat(A)->a.data(); }

SUNLinearSolver make_eigen_linear_solver(int n, int split, std::vector<int> blocks,
                                         SUNContext ctx) {
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return nullptr;
  auto* c = new LsContent;
  c->n = n;
  c->split = split;
  c->blocks = std::move(blocks);
  int maxb = 1;
  for (int b : c->blocks) maxb = std::max(maxb, b);
  c->dinv = Eigen::MatrixXd::Zero(std::max(0, n - split), maxb);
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
