// A controller tuned by `ermcsi-tune run --json` read back, so that what the tuner found is what
// the paper reproduction simulates (`ermcsi-tune simulate --paper-report --pid-normal FILE`):
// the controller kind and its tuned parameters, taken as written.
#pragma once

#include <string>

#include "ermcsi/core/status.h"
#include "ermcsi/sim/controllers.h"

namespace ermcsi {

/// Parses the JSON object of `ermcsi-tune run --json` (`source` names it in messages): the
/// paper's parameters of "controller" with the values of "best" applied. Refuses
/// (kInvalidInput, naming the key): not a tuning result, an unknown controller or parameter, a
/// non-finite value, a partial run ("partial": true) or one that found no feasible point
/// ("feasible": false).
Expected<ControllerSpec> parse_tuned_controller_json(const std::string& text,
                                                     const std::string& source);
/// Reads the file `path` (kIoError if unreadable) and parses it.
Expected<ControllerSpec> load_tuned_controller(const std::string& path);

}  // namespace ermcsi
