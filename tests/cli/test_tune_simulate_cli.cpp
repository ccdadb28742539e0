#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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
                        "saturated_time", "switching_rate", "torque_variation_rate",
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

TEST_CASE("ermcsi-tune simulate --controller mrac runs eq. (3), flags and [controller.mrac] apply",
          "[cli][simulate][mrac]") {
  const auto exact = run_command(sim() + " --controller mrac --duration 0.5 --json");
  REQUIRE(exact.exit_code == 0);
  const auto j = nlohmann::json::parse(exact.out);
  CHECK(j["controller"] == "mrac");
  CHECK(j["metrics"]["peak_applied_torque"][0].get<double>() <= 30.0);
  // A wrong a-priori model, once by flag and once by file: the same run, not the exact one.
  const auto flag = run_command(sim() + " --controller mrac --mrac-model-scale 0.5 --duration 0.5 "
                                        "--json");
  REQUIRE(flag.exit_code == 0);
  const std::string dir = "/tmp/ermcsi-cli-mrac";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/m.toml") << "[controller]\nkind = \"mrac\"\n[controller.mrac]\n"
                                    "model_scale = 0.5\n";
  const auto file = run_command(sim() + " --config " + dir + "/m.toml --duration 0.5 --json");
  REQUIRE(file.exit_code == 0);
  const auto jf = nlohmann::json::parse(flag.out), jt = nlohmann::json::parse(file.out);
  CHECK(jf["metrics"]["iae"] == jt["metrics"]["iae"]);
  CHECK(jf["metrics"]["iae"] != j["metrics"]["iae"]);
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
  CHECK(csv.rfind("t [s],r1 [rad],r2 [rad],theta_bar1 [rad],theta_bar2 [rad],theta1 [rad],"
                  "theta2 [rad],dtheta1 [rad/s],dtheta2 [rad/s],u_cmd1 [N m],u_cmd2 [N m],"
                  "u1 [N m],u2 [N m]\n",
                  0) == 0);
  // 1 ms grid over 0.1 s: header + 101 rows.
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 102);
  const std::string md = ermcsi_test::slurp(dir + "/run.md");
  CHECK(md.find("ermcsi-tune simulate") != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/run-joints.svg"));
  const auto r2 = run_command(sim() + " --duration 0.05 --csv " + dir + "/k.csv");
  REQUIRE(r2.exit_code == 0);
  CHECK(ermcsi_test::slurp(dir + "/k.csv").find(",u2 [N m],KF_1_1 [gain],KF_1_2 [gain],") !=
        std::string::npos);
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

TEST_CASE("ermcsi-tune simulate --json: stepinfo characteristics per joint and reference step",
          "[cli][simulate]") {
  // paper-normal, 2.35 s: joint 1 steps 0 -> 1 at 0, 1 -> 0 at 1, 0 -> 1 at 2 (a 0.35 s window:
  // long enough to rise, too short to settle); joint 2 steps at 0.5 and 1.5. The reference model
  // is critically damped with t_s = 0.3 s (ω_n = 13.3 rad/s): rise 3.36/ω_n = 0.25 s, 2 % settling
  // 5.83/ω_n = 0.44 s, no overshoot. Type 2 follows it, slowed or sped up where the torque limit
  // (30 N m on joint 1) saturates: measured rise 0.18–0.25 s, settling 0.33–0.48 s, overshoot
  // below 1.2 %. The ranges below are the model's figures ± 40 %, wide enough for that and
  // narrow enough to catch a wrong window, sign or threshold.
  const auto r = run_command(sim() + " --duration 2.35 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.out);
  const auto& s = j["step_response"];
  CHECK(s["settling_band"].get<double>() == 0.02);
  REQUIRE(s["joints"].size() == 2);
  const auto& j1 = s["joints"][0];
  REQUIRE(j1["steps"].size() == 3);
  CHECK(j1["steps"][0]["start_time"].get<double>() == 0.0);
  CHECK(j1["steps"][1]["start_time"].get<double>() == 1.0);
  CHECK(j1["steps"][1]["final"].get<double>() == 0.0);
  CHECK(s["joints"][1]["steps"].size() == 2);
  for (const auto* joint : {&j1, &s["joints"][1]})
    for (const auto& step : (*joint)["steps"]) {
      const bool last = step["end_time"].get<double>() == 2.35 && joint == &j1;
      CHECK(step["status"] == (last ? "not settled" : "settled"));
      CHECK(step["rise_time"].get<double>() > 0.6 * 0.2518);
      CHECK(step["rise_time"].get<double>() < 1.4 * 0.2518);
      if (!last) {
        CHECK(step["settling_time"].get<double>() > 0.6 * 0.4375);
        CHECK(step["settling_time"].get<double>() < 1.4 * 0.4375);
        CHECK(std::abs(step["steady_state_error"].get<double>()) < 1e-3);
      }
      CHECK(step["overshoot_percent"].get<double>() < 2.0);
    }
  CHECK(j1["summary"]["steps"] == 3);
  CHECK(j1["summary"]["settled"] == 2);
  CHECK(j1["summary"]["max_settling_time"].is_null());  // the last window is too short
  // Text mode prints one summary line per joint.
  const auto t = run_command(sim() + " --duration 1.2");
  REQUIRE(t.exit_code == 0);
  CHECK_THAT(t.out, Catch::Contains("joint 1: 2 steps"));
}

TEST_CASE("ermcsi-tune simulate refuses flags that do not apply", "[cli][simulate]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--controller type1 --kp 1,2", "--kp: does not apply to --controller type1"},
      {"--threads 3", "--threads: only applies with --paper-report"},
      {"--seed 2", "--seed: scenario 'paper-normal' has no observation noise"},
      {"--scenario paper-noise --seed -1", "--seed"},
      {"--kpp 1", "did you mean '--kp'"},
  };
  for (const auto& [args, message] : cases) {
    INFO(args);
    const auto r = run_command(sim() + " " + args);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
    CHECK(r.out.empty());
  }
  const auto typo = run_command(tool("ermcsi-tune") + " simulat");
  CHECK(typo.exit_code == 2);
  CHECK_THAT(typo.err, Catch::Contains("did you mean 'simulate'"));
}
