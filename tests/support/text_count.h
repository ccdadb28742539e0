// Counting occurrences in generated text (SVG, Markdown), for the report tests.
#pragma once

#include <cstddef>
#include <string>

namespace ermcsi_test {

/// Occurrences of `what` in `text`, overlapping ones included.
inline std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

}  // namespace ermcsi_test
