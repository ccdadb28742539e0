// "Did you mean" for mistyped names: TOML keys, command-line flags and subcommands share one
// rule, the closest known name within a small edit distance.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ermcsi {

/// Levenshtein distance (insertions, deletions, substitutions of single bytes).
std::size_t edit_distance(const std::string& a, const std::string& b);

/// The candidate closest to `word` by edit_distance if it is below `max_distance` (default 3:
/// near misses only; ties go to the first candidate), else "". A candidate that `word` (3 or more
/// characters) is a prefix of counts as distance 1.
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates,
                         std::size_t max_distance = 3);

/// " (did you mean 'x'?)" for closest_name, or "" when nothing is close.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace ermcsi
