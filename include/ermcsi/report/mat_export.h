// MATLAB MAT-file exports of a design and of a simulated trajectory (`ermcsi-design synthesize
// --mat`, `ermcsi-tune simulate --mat`), written with write_mat_file (core/mat_file.h).
#pragma once

#include <string>
#include <vector>

#include "ermcsi/core/mat_file.h"
#include "ermcsi/design/compensator.h"
#include "ermcsi/report/simulation_report.h"
#include "ermcsi/sim/simulator.h"

namespace ermcsi {

/// The variables of `simulate --mat`: `trajectory` (samples x columns, double, the CSV's
/// numbers), `columns` and `units` (1 x columns cell arrays of char: the CSV header and the unit
/// of each column, so trajectory(:, strcmp(columns, 'theta1')) is θ_1 in units{...}).
/// Error when the trajectory was not recorded or K_F is missing for some samples.
Expected<std::vector<MatVariable>> simulation_mat_variables(const SimulationResult& result);

/// The variables of `synthesize --mat`: Abar (Ā, mn x mn, eq. 6), Bbar (mn x m), B_E (mn x m),
/// Q (mn x mn), P (mn x mn, eq. 14) and C_E (m x mn, eq. 15).
std::vector<MatVariable> design_mat_variables(const DesignResult& result);

}  // namespace ermcsi
