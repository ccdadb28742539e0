// write_shortest_double / write_short_decimal against a second method, fmt::format("{}") (the
// formatter the CSV promises to equal), and against the doubles themselves (strtod reads every
// text back to the same bits). The CSV of a real paper run is compared with the straightforward
// fmt formatting of every value, and the streamed file with the in-memory text.
#include <catch2/catch.hpp>
#include <fmt/compile.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "ermcsi/core/file_io.h"
#include "ermcsi/report/simulation_report.h"
#include "report/shortest_double.h"

namespace {

using ermcsi::kShortestDoubleMaxChars;
using ermcsi::kShortestDoubleWriteSlack;

std::string shortest(double v) {
  char buf[kShortestDoubleWriteSlack + 8];
  std::memset(buf, '#', sizeof buf);
  char* end = ermcsi::write_shortest_double(buf, v);
  return {buf, end};
}

// "" when the fast path declines.
std::string short_decimal(double v) {
  char buf[kShortestDoubleWriteSlack + 8];
  char* end = ermcsi::write_short_decimal(buf, v);
  return end ? std::string(buf, end) : std::string();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Compares with fmt and, for finite values, reads the text back; returns the number of failures
// (the first few are reported).
int check(double v) {
  const std::string got = shortest(v), want = fmt::format("{}", v);
  int failures = 0;
  if (got != want || got.size() > kShortestDoubleMaxChars) {
    ++failures;
    UNSCOPED_INFO(fmt::format("{:a}: got '{}', fmt '{}'", v, got, want));
  }
  if (std::isfinite(v) && !same_bits(std::strtod(got.c_str(), nullptr), v)) {
    ++failures;
    UNSCOPED_INFO(fmt::format("{:a}: '{}' does not read back", v, got));
  }
  const std::string fast = short_decimal(v);
  if (!fast.empty() && fast != want) {
    ++failures;
    UNSCOPED_INFO(fmt::format("{:a}: short decimal '{}', fmt '{}'", v, fast, want));
  }
  return failures;
}

double from_bits(std::uint64_t b) {
  double v;
  std::memcpy(&v, &b, sizeof v);
  return v;
}

}  // namespace

TEST_CASE("write_shortest_double equals fmt's {} and reads back: hard cases", "[report][csv]") {
  using L = std::numeric_limits<double>;
  std::vector<double> v = {0.0, -0.0, L::denorm_min(), -L::denorm_min(), L::min(), -L::min(),
                           std::nextafter(L::min(), 0.0), L::max(), -L::max(), L::epsilon(),
                           0.1 + 0.2, 0.1, 1.0 / 3.0, 1e300, -1e300, 1e-300, 1e23, 5e-324,
                           9007199254740993.0, 123456789012345680.0, 1e15, 1e16, 9999999999999998.0,
                           1e-4, 9.9999e-5, 1e-5, 0.00012345678901234567, 2.2250738585072014e-308,
                           L::infinity(), -L::infinity(), L::quiet_NaN()};
  // Every power of ten and its neighbours: the notation switches at 1e-4 and 1e16, and the
  // digit count at every power.
  for (int e = -324; e <= 308; ++e) {
    const double p = std::pow(10.0, e);
    for (const double x : {p, std::nextafter(p, 0.0), std::nextafter(p, L::infinity())})
      for (const double s : {x, -x}) v.push_back(s);
  }
  int failures = 0;
  for (const double x : v) failures += check(x);
  CHECK(failures == 0);
  CHECK(shortest(-0.0) == "-0");
  CHECK(shortest(0.1 + 0.2) == "0.30000000000000004");
  CHECK(shortest(1e300) == "1e+300");
  CHECK(shortest(5e-324) == "5e-324");
}

TEST_CASE("write_shortest_double equals fmt's {} and reads back: random bits and decimals",
          "[report][csv]") {
  std::mt19937_64 rng(20261218);
  int failures = 0;
  for (int i = 0; i < 300000; ++i) failures += check(from_bits(rng()));  // every binade alike
  // Values near the magnitudes of a trajectory (1e-8 .. 1e4) with short and long decimals.
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-8, 4), places(0, 7);
  for (int i = 0; i < 300000; ++i) {
    const double x = mantissa(rng) * std::pow(10.0, exponent(rng));
    const double scale = std::pow(10.0, places(rng));
    failures += check(x) + check(std::round(x * scale) / scale);
  }
  CHECK(failures == 0);
}

TEST_CASE("write_short_decimal takes exactly the decimals with at most 4 places below 1e10",
          "[report][csv]") {
  // Taken, and equal to fmt: the 1 ms grid as the simulator computes it where it is the nearest
  // double to k / 1000, signed zeros, limits, the bound's neighbourhood.
  int grid_hits = 0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-3;
    const std::string fast = short_decimal(t);
    if (t == k / 1000.0) {
      ++grid_hits;
      CHECK(fast == fmt::format("{}", t));
    } else {
      CHECK(fast.empty());  // e.g. 0.009000000000000001: Dragonbox's
    }
  }
  CHECK(grid_hits > 15000);
  CHECK(short_decimal(0.0) == "0");
  CHECK(short_decimal(-0.0) == "-0");
  CHECK(short_decimal(-7.5) == "-7.5");
  CHECK(short_decimal(50.0) == "50");
  CHECK(short_decimal(0.0001) == "0.0001");
  CHECK(short_decimal(-1234.5678) == "-1234.5678");
  CHECK(short_decimal(9999999999.9999) == "9999999999.9999");
  // Declined: more places, the bound, non-finite.
  for (const double x : {0.1 + 0.2, 1e-5, 0.00015, 1e10, -1e10, 1.0 / 3.0,
                         std::numeric_limits<double>::infinity(),
                         std::numeric_limits<double>::quiet_NaN()})
    CHECK(short_decimal(x).empty());
}

TEST_CASE("the 8-digit SWAR block writes every integer below 10^8 (exhaustive)", "[report][csv][long]") {
  // write_short_decimal prints an integer v < 10^8 through one 8-digit block: every block value
  // once, against a decimal counter kept as text.
  std::string want = "0";
  long mismatches = 0;
  for (std::uint32_t i = 0; i < 100000000u; ++i) {
    if (short_decimal(static_cast<double>(i)) != want) ++mismatches;
    int d = static_cast<int>(want.size()) - 1;  // increment the text
    while (d >= 0 && want[static_cast<std::size_t>(d)] == '9') want[static_cast<std::size_t>(d--)] = '0';
    if (d < 0) want.insert(want.begin(), '1');
    else ++want[static_cast<std::size_t>(d)];
  }
  CHECK(mismatches == 0);
}

namespace {

// The straightforward CSV: every value through fmt's compiled "{}" (a second method).
std::string fmt_csv(const ermcsi::SimulationResult& r, std::size_t step) {
  const ermcsi::Trajectory& tr = r.trajectory;
  std::string s;
  for (const ermcsi::TrajectoryColumn& c : ermcsi::simulation_columns(r))
    fmt::format_to(std::back_inserter(s), "{}{} [{}]", s.empty() ? "" : ",", c.name, c.unit);
  s += '\n';
  auto out = std::back_inserter(s);
  for (std::size_t k = 0; k < tr.t.size(); k += step) {
    fmt::format_to(out, FMT_COMPILE("{}"), tr.t[k]);
    for (const auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u, &tr.kf})
      if (k < v->size())
        for (const double x : (*v)[k]) fmt::format_to(out, FMT_COMPILE(",{}"), x);
    s += '\n';
  }
  return s;
}

const ermcsi::SimulationResult& paper_run() {
  static const ermcsi::SimulationResult r = [] {
    ermcsi::Scenario sc = *ermcsi::builtin_scenario("paper-normal");
    sc.duration = 4.0;  // 4,001 rows, 1.4 MB: several stream buffers; saturated torques
    return *ermcsi::simulate_paper(sc, ermcsi::ControllerSpec::paper(ermcsi::ControllerKind::kType2),
                                   ermcsi::SimulatorOptions{});
  }();
  return r;
}

std::string streamed(const ermcsi::SimulationResult& r, int stride) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "ermcsi-test-streamed.csv").string();
  REQUIRE(ermcsi::write_simulation_csv(path, r, stride).ok());
  const std::string text = *ermcsi::read_text_file(path);
  std::filesystem::remove(path);
  return text;
}

}  // namespace

TEST_CASE("simulation_csv of a paper run equals fmt's {} for every value, streamed or not",
          "[report][csv]") {
  const ermcsi::SimulationResult& r = paper_run();
  REQUIRE(r.trajectory.t.size() == 4001);
  const std::string want = fmt_csv(r, 1);
  CHECK(want.size() > 1000000);
  CHECK(ermcsi::simulation_csv(r) == want);
  CHECK(streamed(r, 1) == want);
  CHECK(streamed(r, 7) == fmt_csv(r, 7));
  // The run takes every path: repeats (held reference, saturated torque), short decimals (the
  // time grid) and Dragonbox (the states).
  const ermcsi::Trajectory& tr = r.trajectory;
  int repeats = 0, decimals = 0, saturated = 0;
  for (std::size_t k = 1; k < tr.t.size(); ++k) {
    repeats += tr.r[k](0) == tr.r[k - 1](0);
    decimals += !short_decimal(tr.t[k]).empty();
    saturated += tr.u[k](0) == tr.u[k - 1](0) && tr.u[k](0) != tr.u_cmd[k](0);
  }
  CHECK(repeats > 3000);
  CHECK(decimals > 3000);
  CHECK(saturated > 100);
}

TEST_CASE("simulation_csv: signed zeros and repeats are told apart by bits, not by ==",
          "[report][csv]") {
  ermcsi::SimulationResult r;
  ermcsi::Trajectory& tr = r.trajectory;
  const double col[] = {-0.0, 0.0, 0.0, -0.0, -0.0, 0.1 + 0.2, 0.1 + 0.2, 1e300, 1e300};
  for (std::size_t k = 0; k < std::size(col); ++k) {
    tr.t.push_back(col[k]);
    for (auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u})
      v->push_back(Eigen::VectorXd::Constant(1, col[std::size(col) - 1 - k]));
  }
  const std::string csv = ermcsi::simulation_csv(r);
  CHECK(csv == fmt_csv(r, 1));
  CHECK(csv.substr(csv.find('\n') + 1, 36) == "-0,1e+300,1e+300,1e+300,1e+300,1e+30");
  CHECK(streamed(r, 1) == csv);
}
