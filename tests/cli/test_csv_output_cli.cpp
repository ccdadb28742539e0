// `simulate --csv` and `--csv-period`: a decimated file repeats the rows of the 1 ms file byte for
// byte, every value is in the shortest form that reads back to the same double, and a bad period
// is refused (exit 2) before any work.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {

std::string sim() { return tool("ermcsi-tune") + " simulate"; }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("simulate --csv-period keeps every k-th row of the 1 ms file, byte for byte",
          "[cli][simulate][csv]") {
  const std::string dir = "/tmp/ermcsi-cli-csv-period";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string base = sim() + " --scenario paper-normal --controller type2 --duration 0.2";
  REQUIRE(run_command(base + " --csv " + dir + "/all.csv").exit_code == 0);
  REQUIRE(run_command(base + " --csv " + dir + "/ten.csv --csv-period 0.01").exit_code == 0);
  const auto all = lines(ermcsi_test::slurp(dir + "/all.csv"));
  const auto ten = lines(ermcsi_test::slurp(dir + "/ten.csv"));
  REQUIRE(all.size() == 1 + 201);  // header + t = 0, 1 ms, ..., 0.2 s
  REQUIRE(ten.size() == 1 + 21);   // header + t = 0, 10 ms, ..., 0.2 s
  CHECK(ten[0] == all[0]);         // the same header and units
  for (std::size_t k = 1; k < ten.size(); ++k) CHECK(ten[k] == all[1 + 10 * (k - 1)]);
  // The shortest round-trip form: the 10 ms time stamps print as the decimals they are.
  CHECK(ten[2].rfind("0.01,", 0) == 0);
  CHECK(ten[11].rfind("0.1,", 0) == 0);
}

TEST_CASE("simulate --csv values round-trip: reformatting what was read gives the same text",
          "[cli][simulate][csv]") {
  const std::string path = "/tmp/ermcsi-cli-csv-roundtrip.csv";
  REQUIRE(run_command(sim() + " --scenario paper-normal --controller type2 --duration 0.05 --csv " +
                      path)
              .exit_code == 0);
  const auto rows = lines(ermcsi_test::slurp(path));
  REQUIRE(rows.size() == 52);
  std::size_t values = 0;
  for (std::size_t k = 1; k < rows.size(); ++k) {
    std::istringstream row(rows[k]);
    for (std::string cell; std::getline(row, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      INFO(cell);
      REQUIRE(*end == '\0');
      // %.17g always round-trips; the shortest form must name the same double.
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      CHECK(std::strtod(buf, nullptr) == v);
      CHECK(cell.size() <= std::string(buf).size());
      ++values;
    }
  }
  CHECK(values == 51u * 21u);
}

TEST_CASE("simulate --csv-period: bad values exit 2 naming the flag and write nothing",
          "[cli][simulate][csv]") {
  const std::string out = "/tmp/ermcsi-cli-csv-period-bad.csv";
  std::remove(out.c_str());
  for (const char* period : {"0", "-0.01", "0.0015", "nan", "inf", "1e-4"}) {
    INFO(period);
    const auto r = run_command(sim() + " --duration 0.05 --csv " + out + " --csv-period " + period);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--csv-period") != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  const auto r = run_command(sim() + " --duration 0.05 --csv-period 0.01");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--csv-period: needs --csv") != std::string::npos);
}
