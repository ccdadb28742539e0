// ermcsi-tune campaign end to end: the same JSON on 1 and 2 threads, the worst sample replayed
// by `simulate --config` to the same metric, and a stopped campaign finished by --resume to the
// same bytes as an uninterrupted one.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::slurp;
using ermcsi_test::tool;

namespace {

std::string scratch(const std::string& name) {
  const std::string dir = "/tmp/ermcsi-test-campaign-cli-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// A small campaign: 4 samples of paper-noise for 0.3 s, type 1 and PID, default uncertainties.
std::string campaign() {
  return tool("ermcsi-tune") +
         " campaign --scenario paper-noise --duration 0.3 --samples 4 --controller type1,pid "
         "--require iae=0.002 --json";
}

}  // namespace

TEST_CASE("ermcsi-tune campaign: same JSON on 1 and 2 threads, worst sample replays exactly",
          "[cli][campaign]") {
  const std::string worst = scratch("worst");
  const auto one = run_command(campaign() + " --threads 1 --worst-dir " + worst +
                               " --results " + scratch("one.jsonl"));
  REQUIRE(one.exit_code == 0);
  const auto two = run_command(campaign() + " --threads 2");
  REQUIRE(two.exit_code == 0);
  CHECK(one.out == two.out);
  CHECK(one.out.find("wall") == std::string::npos);
  const auto j = nlohmann::json::parse(one.out);
  CHECK(j["campaign"]["finished"] == 4);
  const auto& type1 = j["controllers"][0];
  CHECK(type1["name"] == "type1");
  CHECK(type1["metrics"]["iae"]["n"] == 4);
  CHECK(type1["requirements"][0]["n"] == 4);
  CHECK(j["differences"].size() == 14);  // the metrics both controllers have (with stepinfo)
  // The results file: a header and one line per sample and controller.
  const std::string lines = slurp(scratch("one.jsonl"));
  CHECK(std::count(lines.begin(), lines.end(), '\n') == 1 + 8);
  // Replaying the worst-IAE sample gives its IAE to the bit (Σ over the joints, same order).
  const auto replay = run_command(tool("ermcsi-tune") + " simulate --config " + worst +
                                  "/type1-iae.toml --json");
  REQUIRE(replay.exit_code == 0);
  const auto sim = nlohmann::json::parse(replay.out);
  double iae = 0.0;
  for (const auto& v : sim["metrics"]["iae"]) iae += v.get<double>();
  CHECK(iae == type1["metrics"]["iae"]["worst"]["value"].get<double>());
  const auto replay_pid = run_command(tool("ermcsi-tune") + " simulate --config " + worst +
                                      "/pid-peak_commanded_torque.toml --json");
  REQUIRE(replay_pid.exit_code == 0);
  const auto p = nlohmann::json::parse(replay_pid.out)["metrics"]["peak_commanded_torque"];
  CHECK(std::max(p[0].get<double>(), p[1].get<double>()) ==
        j["controllers"][1]["metrics"]["peak_commanded_torque"]["worst"]["value"].get<double>());
}

TEST_CASE("ermcsi-tune campaign: a campaign stopped by --max-time is finished by --resume",
          "[cli][campaign]") {
  const std::string results = scratch("stopped.jsonl");
  const auto full = run_command(campaign());
  REQUIRE(full.exit_code == 0);
  const auto stopped = run_command(campaign() + " --max-time 1e-9 --results " + results);
  CHECK(stopped.exit_code == 1);
  CHECK(stopped.err.find("--resume") != std::string::npos);
  CHECK(nlohmann::json::parse(stopped.out)["campaign"]["partial"] == true);
  const auto resumed = run_command(campaign() + " --results " + results + " --resume");
  REQUIRE(resumed.exit_code == 0);
  CHECK(resumed.out == full.out);
  // A changed campaign is refused naming the field, and the file is left as it was.
  const std::string before = slurp(results);
  const auto changed = run_command(tool("ermcsi-tune") +
                                   " campaign --scenario paper-noise --duration 0.3 --samples 5 "
                                   "--controller type1,pid --json --results " + results + " --resume");
  CHECK(changed.exit_code == 2);
  CHECK(changed.err.find("samples (file: 4, now: 5)") != std::string::npos);
  CHECK(slurp(results) == before);
  std::filesystem::remove_all(std::filesystem::path(results).parent_path());
}
