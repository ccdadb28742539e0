// Determinism through the real executables (issue 6): the same inputs and seed give the same JSON,
// byte for byte once the wall-clock fields are removed, across runs and across thread counts.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {

// Removes wall-clock measurements (keys ending in "wall_seconds") and the thread count, the only
// fields allowed to differ, at any depth.
void strip_timing(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& key = it.key();
      const bool timing = key.size() >= 12 && key.compare(key.size() - 12, 12, "wall_seconds") == 0;
      if (timing || key == "threads") {
        it = j.erase(it);
      } else {
        strip_timing(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& e : j) strip_timing(e);
  }
}

std::string canonical(const std::string& json_text) {
  nlohmann::json j = nlohmann::json::parse(json_text);
  strip_timing(j);
  return j.dump();
}

}  // namespace

TEST_CASE("ermcsi-tune simulate with noise gives identical JSON on every run", "[cli][determinism]") {
  const std::string cmd =
      tool("ermcsi-tune") + " simulate --scenario paper-noise --duration 1.5 --seed 7 --json";
  const auto a = run_command(cmd);
  const auto b = run_command(cmd);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(canonical(a.out) == canonical(b.out));
  // A different seed must give a different noise realisation, hence different metrics: the
  // comparison above is not vacuous.
  const auto c = run_command(tool("ermcsi-tune") +
                             " simulate --scenario paper-noise --duration 1.5 --seed 8 --json");
  REQUIRE(c.exit_code == 0);
  CHECK(canonical(a.out) != canonical(c.out));
}

TEST_CASE("ermcsi-tune run gives identical JSON with 1 and 2 threads and on a rerun",
          "[cli][determinism]") {
  const auto dir = std::filesystem::temp_directory_path() / "ermcsi-determinism";
  std::filesystem::create_directories(dir);
  const auto config = dir / "tiny.toml";
  // Two short windows, one with velocity noise, and a global search only: small but it exercises
  // the parallel evaluation of one candidate's scenarios.
  std::ofstream(config) << R"([tune]
pid_baseline = false
validation = false
step_responses = false
[[tune.parameter]]
name = "d"
[[tune.parameter]]
name = "beta"
[[tune.scenario]]
name = "paper-strict"
duration = 0.6
[[tune.scenario]]
name = "paper-noise"
duration = 0.6
[tune.optimizer]
max_evals = 8
local = "none"
refine = "none"
)";
  const std::string base = tool("ermcsi-tune") + " run --config " + config.string() +
                           " --seed 3 --json --no-report";
  const auto one = run_command(base + " --threads 1");
  const auto two = run_command(base + " --threads 2");
  const auto again = run_command(base + " --threads 2");
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  REQUIRE(again.exit_code == 0);
  CHECK(canonical(one.out) == canonical(two.out));
  CHECK(canonical(two.out) == canonical(again.out));
  CHECK(nlohmann::json::parse(one.out).at("evaluations").get<int>() >= 1);
}
