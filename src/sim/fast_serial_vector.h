// Internal: compiled replacements for the serial N_Vector kernels CVODE calls every step.
// Debian's libsundials 6.4 is built without optimisation (its N_VWSqrSumLocal_Serial keeps every
// loop variable on the stack), and with ~40 states the vector kernels, not the model, were over
// half the run time. The kernels here do the same arithmetic in the same order, so results are
// unchanged; only the ops table of the vector (and of CVODE's clones of it) is redirected.
#pragma once

#include <sundials/sundials_nvector.h>

namespace ermcsi {

/// Points the ops of a serial vector (made by N_VNew_Serial) at optimised kernels, including the
/// fused and vector-array operations. Clones made afterwards (N_VClone) inherit them.
void install_fast_serial_ops(N_Vector v);

}  // namespace ermcsi
