#include "ermcsi/core/limits.h"

#include <fmt/format.h>

#include "ermcsi/core/checks.h"

namespace ermcsi::limits {

std::string raise_hint(const char* constant) {
  return fmt::format(
      " (a resource limit: raise ermcsi::limits::{} in include/ermcsi/core/limits.h and rebuild)",
      constant);
}

Status require_int_within_limit(const std::string& field, long long value, long long lower,
                                long long limit, const char* constant) {
  const Status st = require_int_in_range(field, value, lower, limit);
  if (st.ok() || value < lower) return st;
  return make_error(st.code(), st.message() + raise_hint(constant));
}

}  // namespace ermcsi::limits
