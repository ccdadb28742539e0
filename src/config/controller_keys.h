// The controller parameter keys shared by the simulation ([controller]) and tuning ([tune.base])
// TOML tables, read in one place so both files accept exactly the same names.
#pragma once

#include "ermcsi/config/toml_reader.h"
#include "ermcsi/sim/controllers.h"

namespace ermcsi {

/// Reads alpha, beta, eps, eps0, gamma, tau (eqs. 21–22) and d (eq. 20) into `spec`.
Status read_filter_keys(const TableReader& t, ControllerSpec* spec);

/// Reads the MRAC table ([controller.mrac]: alpha, beta, posture, model_scale; eq. (3)) into
/// `mrac`.
Status read_mrac_keys(const TableReader& t, MracParameters* mrac);

}  // namespace ermcsi
