// Internal: a SUNMatrix over an Eigen dense matrix and a SUNLinearSolver for CVODE's Newton
// matrix M = I − γJ, either a plain Eigen LU or a Schur complement on the adaptive-gain filter
// block. The filter states z enter only through u (m rows) and their own dynamics ∂ż/∂z are
// block diagonal with tiny blocks (the filter order), so
//   M = [M11 M12; M21 M22],  S = M11 − M12 M22⁻¹ M21  (core_size x core_size)
// replaces a 36 x 36 LU by a 12 x 12 one plus block-diagonal work; M12 has only the m nonzero
// rows of the joint accelerations, which the solver finds and exploits.
//
// The matrix stores J once and represents M = scale·J + shift·I lazily: CVODE copies its saved
// Jacobian and forms I − γJ at every linear-solver setup (about one in six steps), and doing
// that on the dense n x n array cost more than the Schur solve itself.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

#include <vector>

namespace ermcsi {

/// A SUNMatrix (SUNMATRIX_CUSTOM) holding an n x n matrix as scale·J + shift·I.
SUNMatrix make_eigen_matrix(int n, SUNContext ctx);
/// Column-major storage of J for a Jacobian routine to fill completely, before the next setup;
/// resets the matrix to M = J (scale 1, shift 0). Each call marks J as new, which is when the
/// Schur solver re-examines its sparsity.
double* eigen_matrix_jacobian_storage(SUNMatrix A);

/// split = n: plain LU. split < n: Schur complement; `blocks` are the sizes of the diagonal
/// blocks of M22 in order (summing to n − split, each >= 1; otherwise nullptr). fixed_size: the
/// core sizes of the two-joint paper loops (8, 10, 12) use compile-time sized kernels (the same
/// arithmetic: false is the run-time sized path, for tests that compare the two).
SUNLinearSolver make_eigen_linear_solver(int n, int split, std::vector<int> blocks, SUNContext ctx,
                                         bool fixed_size = true);

}  // namespace ermcsi
