#include "ermcsi/report/json_values.h"

#include <cmath>

namespace ermcsi {

nlohmann::json json_number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return nullptr;
  return v > 0 ? "inf" : "-inf";
}

}  // namespace ermcsi
