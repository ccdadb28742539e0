#include "ermcsi/core/checks.h"

#include <fmt/format.h>

#include <cmath>

namespace ermcsi {

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

Status require_finite(const std::string& field, double value) {
  if (std::isfinite(value)) return Status::Ok();
  return invalid_input(fmt::format("{}: value {} is not a finite number", field,
                                   format_number(value)));
}

Status require_greater(const std::string& field, double value, double lower) {
  if (std::isfinite(value) && value > lower) return Status::Ok();
  return invalid_input(fmt::format("{}: value {} is outside the allowed range ({}, inf)", field,
                                   format_number(value), format_number(lower)));
}

Status require_in_range(const std::string& field, double value, double lower, double upper,
                        bool lower_open, bool upper_open) {
  const bool above = lower_open ? value > lower : value >= lower;
  const bool below = upper_open ? value < upper : value <= upper;
  if (std::isfinite(value) && above && below) return Status::Ok();
  return invalid_input(fmt::format("{}: value {} is outside the allowed range {}{}, {}{}", field,
                                   format_number(value), lower_open ? "(" : "[",
                                   format_number(lower), format_number(upper),
                                   upper_open ? ")" : "]"));
}

Status require_int_in_range(const std::string& field, long long value, long long lower,
                            long long upper) {
  if (value >= lower && value <= upper) return Status::Ok();
  return invalid_input(fmt::format("{}: value {} is outside the allowed range [{}, {}]", field,
                                   value, lower, upper));
}

}  // namespace ermcsi
