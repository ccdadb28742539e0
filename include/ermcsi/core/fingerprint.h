// Settings fingerprints ("key=value|key=value|name:a:b|...") and a readable account of how two of
// them differ, for messages such as a refused --resume: "seed 1 ≠ 2" instead of both strings.
#pragma once

#include <string>

namespace ermcsi {

/// The fields of `found` and `expected` (split at '|') that differ, one-line: a field is named by
/// its text before '=' (or before the first ':'), so "seed=1" vs "seed=2" reads "seed 1 ≠ 2";
/// fields only one side has are listed as "only in <found_name>: …" / "only in <expected_name>:
/// …". Values longer than 60 characters are shortened. "" when the fingerprints are equal.
std::string fingerprint_difference(const std::string& found, const std::string& expected,
                                   const std::string& found_name = "checkpoint",
                                   const std::string& expected_name = "this run");

}  // namespace ermcsi
