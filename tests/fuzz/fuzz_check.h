// What every fuzz target asserts: a parser returns a value, or a clean error (non-empty, one
// printable line, an input error rather than anything else). Anything else aborts, which
// libFuzzer reports.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

#include "ermcsi/core/status.h"

namespace ermcsi_fuzz {

inline void require(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
    std::abort();
  }
}

inline void require_clean_error(const ermcsi::Error& error) {
  require(!error.message.empty(), "error message is empty");
  require(error.message.find('\n') == std::string::npos, "error message has a newline");
  // Nor any other control character: a '\r' or an escape sequence would overwrite or recolour
  // the line on a terminal (status.h's factories write them as C escapes).
  for (const char c : error.message)
    require(static_cast<unsigned char>(c) >= 0x20 && c != 0x7f,
            "error message has a control character");
  require(error.code == ermcsi::ErrorCode::kInvalidInput || error.code == ermcsi::ErrorCode::kIoError,
          "parser error is not an input error");
}

}  // namespace ermcsi_fuzz
