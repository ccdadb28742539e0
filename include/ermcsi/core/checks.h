// Validation helpers shared by every Options::Validate(): each returns an error whose one-line
// message names the field, the offending value and the allowed range.
#pragma once

#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi {

/// Formats a double for messages: shortest round-trip form, "nan", "inf", "-inf".
std::string format_number(double value);

/// Error unless `value` is finite.
Status require_finite(const std::string& field, double value);

/// Error unless `value` is finite and `value > lower` (strict).
Status require_greater(const std::string& field, double value, double lower);

/// Error unless `value` is finite and lies in [lower, upper] (or (lower, upper] etc. when the
/// corresponding `*_open` flag is set). The message shows the interval in that notation.
Status require_in_range(const std::string& field, double value, double lower, double upper,
                        bool lower_open = false, bool upper_open = false);

/// Error unless the integer `value` lies in [lower, upper].
Status require_int_in_range(const std::string& field, long long value, long long lower,
                            long long upper);

}  // namespace ermcsi
