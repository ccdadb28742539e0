// One JSON encoding of numbers for every tool's --json output: finite values as numbers,
// ±infinity as the strings "inf"/"-inf" (as `ermcsi-verify --json` specifies), NaN as null.
#pragma once

#include <nlohmann/json.hpp>

namespace ermcsi {

/// `v` as JSON: a number, "inf", "-inf", or null for NaN.
nlohmann::json json_number(double v);

}  // namespace ermcsi
