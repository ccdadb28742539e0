// Error messages: one printable line whatever bytes the user's input put into them.
#include <catch2/catch.hpp>
#include <string>

#include "ermcsi/core/status.h"

using namespace ermcsi;

TEST_CASE("escape_control_chars writes control characters as C escapes and keeps the rest",
          "[core][status]") {
  CHECK(escape_control_chars("q: 'a b' (did you mean 'x'?)") == "q: 'a b' (did you mean 'x'?)");
  CHECK(escape_control_chars(std::string("a\nb\rc\td\x7f", 8) + std::string(1, '\0')) ==
        "a\\nb\\rc\\td\\x7f\\x00");
  CHECK(escape_control_chars("caf\xc3\xa9") == "caf\xc3\xa9");  // UTF-8 passes through
}

TEST_CASE("every error factory returns a one-line message", "[core][status]") {
  const std::string value = std::string("x\ny", 3);
  for (const Error& e : {invalid_input(value), io_error(value), numerical_failure(value)}) {
    CHECK(e.message == "x\\ny");
  }
}
