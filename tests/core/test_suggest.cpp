// Did-you-mean suggestions, fingerprint differences and matrix arguments (inline or file).
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ermcsi/core/fingerprint.h"
#include "ermcsi/core/parse.h"
#include "ermcsi/core/suggest.h"

using namespace ermcsi;

TEST_CASE("edit_distance and closest_name", "[core][suggest]") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("--kpp", "--kp") == 1);
  CHECK(edit_distance("abc", "") == 3);
  const std::vector<std::string> flags{"--kp", "--ki", "--kd", "--settling-time"};
  CHECK(closest_name("--kpp", flags) == "--kp");
  CHECK(closest_name("--setling-time", flags) == "--settling-time");
  CHECK(closest_name("--frobnicate", flags).empty());  // nothing near: no suggestion
  CHECK(did_you_mean("ident", {"paper", "identity"}) == " (did you mean 'identity'?)");
  CHECK(did_you_mean("zzz", {"paper", "identity"}).empty());
  CHECK(closest_name("--sett", flags) == "--settling-time");  // a prefix
  CHECK(closest_name("--k", flags).empty() == false);         // "--k" → distance 1 to "--kp"
}

TEST_CASE("fingerprint_difference names only the fields that differ", "[core][fingerprint]") {
  const std::string a = "ctrl=type1|ref=pid|paper-normal:-:mean:1|seed=1|xtol=1e-4|nlopt";
  CHECK(fingerprint_difference(a, a).empty());
  const std::string b = "ctrl=type1|ref=pid|paper-normal:-:mean:1|seed=2|xtol=1e-4|nlopt";
  CHECK(fingerprint_difference(a, b) == "seed 1 ≠ 2");
  const std::string c = "ctrl=type2|ref=pid|paper-normal:5:mean:1|seed=1|xtol=1e-4|bobyqa";
  CHECK(fingerprint_difference(a, c) ==
        "ctrl type1 ≠ type2, paper-normal -:mean:1 ≠ 5:mean:1, only in checkpoint: nlopt, "
        "only in this run: bobyqa");
  // A field added on one side only.
  CHECK(fingerprint_difference("x=1", "x=1|robot=puma:6") == "only in this run: robot=puma:6");
  // Long values are shortened, so the message stays one readable line.
  const std::string long_a = "base=" + std::string(100, '1'), long_b = "base=" + std::string(100, '2');
  const std::string d = fingerprint_difference(long_a, long_b);
  CHECK(d.size() < 140);
  CHECK(d.rfind("base ", 0) == 0);
}

TEST_CASE("read_matrix_argument: MATLAB brackets inline, anything else a file", "[core][parse]") {
  auto inline_m = read_matrix_argument("[0 1; -4 -4]", "--A");
  REQUIRE(inline_m);
  CHECK(inline_m->rows() == 2);
  CHECK((*inline_m)(1, 0) == -4.0);
  const std::string path = "/tmp/ermcsi-test-matrix-argument.txt";
  std::ofstream(path) << "1 2\n3 4\n";
  auto file = read_matrix_argument(path, "--A");
  REQUIRE(file);
  CHECK((*file)(1, 1) == 4.0);
  std::remove(path.c_str());
  auto missing = read_matrix_argument(path, "--A");
  REQUIRE_FALSE(missing);
  CHECK(missing.message().rfind("--A: ", 0) == 0);
  auto ragged = read_matrix_argument("[0 1; -4]", "--Q");
  REQUIRE_FALSE(ragged);
  CHECK(ragged.message().find("--Q") != std::string::npos);
}
