#include <catch2/catch.hpp>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/file_io.h"
#include "ermcsi/core/limits.h"
#include "ermcsi/core/parse.h"

using namespace ermcsi;

TEST_CASE("parse_coefficient_list accepts commas and spaces", "[core][parse]") {
  auto v = parse_coefficient_list(" 1, 2e3  0.5,-4 ", "--coeffs");
  REQUIRE(v.ok());
  REQUIRE(*v == std::vector<double>{1.0, 2000.0, 0.5, -4.0});
}

TEST_CASE("parse_coefficient_list refuses empty, text and non-finite", "[core][parse]") {
  auto empty = parse_coefficient_list(" , ", "--num");
  REQUIRE_FALSE(empty.ok());
  CHECK(empty.message().find("--num") != std::string::npos);
  CHECK(empty.error().code == ErrorCode::kInvalidInput);
  CHECK_FALSE(parse_coefficient_list("1,x", "--num").ok());
  CHECK_FALSE(parse_coefficient_list("1,nan", "--num").ok());
  CHECK_FALSE(parse_coefficient_list("1,inf", "--num").ok());
  CHECK_FALSE(parse_coefficient_list("1e999", "--num").ok());
  CHECK_FALSE(parse_coefficient_list("1.0.0", "--num").ok());
}

TEST_CASE("parse_matrix_text reads rows, comments and reports ragged rows by line", "[core][parse]") {
  auto m = parse_matrix_text("# header\n1 2, 3\n\n4\t5 6 # tail\n", "A.txt");
  REQUIRE(m.ok());
  REQUIRE(m->rows() == 2);
  REQUIRE(m->cols() == 3);
  CHECK((*m)(1, 2) == 6.0);
  auto ragged = parse_matrix_text("1 2\n3\n", "A.txt");
  REQUIRE_FALSE(ragged.ok());
  CHECK(ragged.message().rfind("A.txt:2:", 0) == 0);
  auto text = parse_matrix_text("1 2\n3 abc\n", "B.txt");
  REQUIRE_FALSE(text.ok());
  CHECK(text.message().rfind("B.txt:2:", 0) == 0);
  CHECK_FALSE(parse_matrix_text("# nothing\n\n", "C.txt").ok());
}

TEST_CASE("range checks name the field and the interval", "[core][checks]") {
  auto s = require_in_range("d", 0.5, 0.5, 1e9, true, false);
  REQUIRE_FALSE(s.ok());
  CHECK(s.message() == "d: value 0.5 is outside the allowed range (0.5, 1000000000]");
  CHECK(require_greater("ts", -1, 0).message() == "ts: value -1 is outside the allowed range (0, inf)");
  CHECK_FALSE(require_finite("x", std::nan("")).ok());
  CHECK(require_in_range("x", 1.0, 0.0, 2.0).ok());
}

TEST_CASE("write_file_atomic replaces a file whole and refuses a bad directory", "[core][io]") {
  const std::string dir = "/tmp/ermcsi-test-io";
  std::system(("rm -rf " + dir).c_str());
  const std::string path = dir + "/sub/report.md";
  REQUIRE(write_file_atomic(path, "first").ok());
  REQUIRE(write_file_atomic(path, "second").ok());
  auto text = read_text_file(path);
  REQUIRE(text.ok());
  CHECK(*text == "second");
  REQUIRE(write_file_atomic(dir + "/plain", "x").ok());
  auto bad = write_file_atomic(dir + "/plain/inside.md", "x");
  REQUIRE_FALSE(bad.ok());
  CHECK(bad.error().code == ErrorCode::kIoError);
  CHECK_FALSE(read_text_file(dir + "/missing").ok());
}

TEST_CASE("resource limits name the field, the range and how to raise the limit", "[core][limits]") {
  using namespace ermcsi;
  CHECK(limits::require_int_within_limit("dof", 64, 1, limits::kMaxDof, "kMaxDof").ok());
  const Status above = limits::require_int_within_limit("dof", 65, 1, limits::kMaxDof, "kMaxDof");
  REQUIRE(!above.ok());
  CHECK(above.code() == ErrorCode::kInvalidInput);
  CHECK(above.message().find("dof: value 65") != std::string::npos);
  CHECK(above.message().find("[1, 64]") != std::string::npos);
  CHECK(above.message().find("ermcsi::limits::kMaxDof in include/ermcsi/core/limits.h") !=
        std::string::npos);
  // Below the lower bound is an ordinary range error: no limit to raise.
  const Status below = limits::require_int_within_limit("dof", 0, 1, limits::kMaxDof, "kMaxDof");
  REQUIRE(!below.ok());
  CHECK(below.message().find("limits") == std::string::npos);
}
