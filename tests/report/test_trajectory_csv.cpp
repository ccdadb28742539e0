// simulation_csv: every value must read back to the identical double (shortest round-trip
// formatting), the header is unchanged, and a stride keeps every k-th sample from the first.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ermcsi/report/simulation_report.h"

namespace {

using ermcsi::SimulationResult;

// Two joints, a 2x4 gain: 21 columns, as the paper runs. Values are hard cases for a formatter:
// random doubles over many binades, subnormals, ±0, the extremes, ties of the shortest form.
SimulationResult hard_trajectory(int samples) {
  SimulationResult r;
  ermcsi::Trajectory& tr = r.trajectory;
  tr.kf_rows = 2;
  tr.kf_cols = 4;
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> exponent(-320, 308);
  std::uniform_real_distribution<double> mantissa(-10.0, 10.0);
  const double specials[] = {0.0,
                             -0.0,
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             -std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::epsilon(),
                             0.1,
                             1.0 / 3.0,
                             5e-324,
                             1e23,
                             9007199254740993.0};
  std::size_t s = 0;
  auto next = [&] {
    if (s < std::size(specials)) return specials[s++];
    return mantissa(rng) * std::pow(10.0, exponent(rng));
  };
  auto vec = [&](int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = next();
    return v;
  };
  for (int k = 0; k < samples; ++k) {
    tr.t.push_back(1e-3 * k);
    for (auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u})
      v->push_back(vec(2));
    tr.kf.push_back(vec(8));
  }
  return r;
}

std::vector<std::vector<double>> parse(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) {
      char* end = nullptr;
      row.push_back(std::strtod(c.c_str(), &end));
      REQUIRE(*end == '\0');
    }
    rows.push_back(row);
  }
  return rows;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("simulation_csv: every value reads back bit for bit, header unchanged", "[report][csv]") {
  const SimulationResult r = hard_trajectory(200);
  std::string header;
  const auto rows = parse(ermcsi::simulation_csv(r), &header);
  CHECK(header ==
        "t [s],r1 [rad],r2 [rad],theta_bar1 [rad],theta_bar2 [rad],theta1 [rad],theta2 [rad],"
        "dtheta1 [rad/s],dtheta2 [rad/s],u_cmd1 [N m],u_cmd2 [N m],u1 [N m],u2 [N m],"
        "KF_1_1 [gain],KF_1_2 [gain],KF_1_3 [gain],KF_1_4 [gain],KF_2_1 [gain],KF_2_2 [gain],"
        "KF_2_3 [gain],KF_2_4 [gain]");
  const ermcsi::Trajectory& tr = r.trajectory;
  REQUIRE(rows.size() == tr.t.size());
  std::size_t mismatches = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    REQUIRE(rows[k].size() == 21);
    std::vector<double> want{tr.t[k]};
    for (const auto* v : {&tr.r, &tr.theta_bar, &tr.theta, &tr.dtheta, &tr.u_cmd, &tr.u})
      for (int j = 0; j < 2; ++j) want.push_back((*v)[k](j));
    for (int i = 0; i < 8; ++i) want.push_back(tr.kf[k](i));
    for (std::size_t c = 0; c < want.size(); ++c) mismatches += !same_bits(rows[k][c], want[c]);
  }
  CHECK(mismatches == 0);
}

TEST_CASE("simulation_csv: stride k keeps samples 0, k, 2k, ..., an empty trajectory is the header",
          "[report][csv]") {
  const SimulationResult r = hard_trajectory(25);
  std::string header;
  const auto all = parse(ermcsi::simulation_csv(r), &header);
  const auto every7 = parse(ermcsi::simulation_csv(r, 7), &header);
  REQUIRE(every7.size() == 4);  // samples 0, 7, 14, 21
  for (std::size_t k = 0; k < every7.size(); ++k)
    for (std::size_t c = 0; c < 21; ++c) CHECK(same_bits(every7[k][c], all[7 * k][c]));
  SimulationResult empty;
  CHECK(ermcsi::simulation_csv(empty) == "t [s]\n");
}
