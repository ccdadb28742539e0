#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {
std::string sim() { return tool("ermcsi-tune") + " simulate"; }
}  // namespace

TEST_CASE("ermcsi-tune simulate --json prints the metrics and solver keys", "[cli][simulate]") {
  const auto r = run_command(sim() + " --scenario paper-normal --controller type2 --duration 0.5 "
                                     "--json --check-convergence");
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"iae", "ise", "itae", "max_sink_theta1", "peak_commanded_torque",
                        "peak_applied_torque", "saturated_fraction", "control_effort",
                        "kf_norm_final", "kf_integrator_norm_final", "kf_norm_slope_last_third"})
    CHECK(j["metrics"].contains(k));
  CHECK(j["metrics"]["iae"].size() == 2);
  for (const char* k : {"steps", "rhs_evaluations", "wall_seconds", "convergence_error"})
    CHECK(j["solver"].contains(k));
  // The default tolerances keep θ within 1e-6 rad of the 100x tighter run.
  CHECK(j["solver"]["convergence_error"].get<double>() < 1e-6);
  // Applied torque never exceeds the limits 30/11 N m.
  CHECK(j["metrics"]["peak_applied_torque"][0].get<double>() <= 30.0);
  CHECK(j["metrics"]["peak_applied_torque"][1].get<double>() <= 11.0);
}

TEST_CASE("ermcsi-tune simulate writes the CSV with the issue's columns and a report",
          "[cli][simulate]") {
  const std::string dir = "/tmp/ermcsi-cli-sim";
  std::filesystem::remove_all(dir);
  const auto r = run_command(sim() + " --controller pid --kp 500,60 --ki 1000,100 --kd 30,4 "
                                     "--duration 0.1 --csv " + dir + "/run.csv --report " + dir +
                             "/run.md");
  REQUIRE(r.exit_code == 0);
  const std::string csv = ermcsi_test::slurp(dir + "/run.csv");
  CHECK(csv.rfind("t,r1,r2,theta_bar1,theta_bar2,theta1,theta2,dtheta1,dtheta2,u_cmd1,u_cmd2,u1,"
                  "u2\n",
                  0) == 0);
  // 1 ms grid over 0.1 s: header + 101 rows.
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 102);
  const std::string md = ermcsi_test::slurp(dir + "/run.md");
  CHECK(md.find("ermcsi-tune simulate") != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/run-joints.svg"));
  const auto r2 = run_command(sim() + " --duration 0.05 --csv " + dir + "/k.csv");
  REQUIRE(r2.exit_code == 0);
  CHECK(ermcsi_test::slurp(dir + "/k.csv").find(",u2,KF_1_1,KF_1_2,") != std::string::npos);
}

TEST_CASE("ermcsi-tune simulate: bad input exits 2 naming the field, writes nothing",
          "[cli][simulate]") {
  const std::string out = "/tmp/ermcsi-cli-sim-bad.csv";
  std::remove(out.c_str());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--scenario nope", "--scenario"},
      {"--alpha nan", "alpha"},
      {"--duration 0", "duration"},
      {"--duration -1", "duration"},
      {"--sample-rate 3 --duration 1.1", "sample_rate"},
      {"--controller pid --kp 1", "kp"},
      {"--d 0.4", "d:"},
      {"--controller typo", "--controller"},
      {"--rtol 0.5", "rtol"},
  };
  for (const auto& [args, field] : cases) {
    INFO(args);
    const auto r = run_command(sim() + " " + args + " --csv " + out);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(field) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // Negative torque limits through a config file.
  const std::string cfg = "/tmp/ermcsi-cli-sim-bad.toml";
  {
    FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs("[scenario]\ntorque_limits = [-30.0, 11.0]\n", f);
    std::fclose(f);
  }
  auto r = run_command(sim() + " --config " + cfg);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("torque_limits[1]") != std::string::npos);
  {
    FILE* f = std::fopen(cfg.c_str(), "w");
    std::fputs("[controller]\nalpah = 1e7\n", f);
    std::fclose(f);
  }
  r = run_command(sim() + " --config " + cfg);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("alpah") != std::string::npos);
}

TEST_CASE("ermcsi-tune simulate: wall-time limit gives a clear 'too slow' outcome",
          "[cli][simulate]") {
  const auto r = run_command(sim() + " --scenario paper-noise --max-wall-seconds 0.05");
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("too slow") != std::string::npos);
}
