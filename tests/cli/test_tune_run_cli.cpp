// `ermcsi-tune run` end to end: refusals before any simulation (exit 2), the up-front type-2
// OSP stop (exit 1), and one tiny run with --json, a report, a checkpoint and --resume.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_command.h"

using ermcsi_test::run_command;
using ermcsi_test::tool;

namespace {
std::string run() { return tool("ermcsi-tune") + " run"; }
std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "ermcsi-tune-run-cli";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
// A tiny problem: two 0.6 s windows, no PID, no validation runs.
const char* kTiny = R"([tune]
pid_baseline = false
validation = false
step_responses = false
[[tune.parameter]]
name = "d"
[[tune.scenario]]
name = "paper-strict"
duration = 0.6
[[tune.scenario]]
name = "paper-normal"
duration = 0.6
[tune.optimizer]
max_evals = 6
local = "none"
refine = "none"
threads = 2
)";
}  // namespace

TEST_CASE("ermcsi-tune run refuses bad input with exit 2 and writes nothing", "[cli][tune]") {
  const std::string report = "/tmp/ermcsi-tune-run-cli/never.md";
  std::filesystem::remove(report);
  const std::string tail = " --report " + report;
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"--params alpha,zeta", "unknown parameter 'zeta'"},
      {"--max-evals 0", "--max-evals"},
      {"--scenarios ''", "scenario set is empty"},
      {"--scenarios paper-strikt", "paper-strikt"},
      {"--algorithm GN_FOO", "GN_FOO"},
      {"--resume", "--resume"},
      {"--config " + write_temp("inv.toml", "[[tune.parameter]]\nname = \"d\"\nlower = 1.5\nupper = 0.9\n"),
       "d.upper"},
      {"--config " + write_temp("start.toml", "[[tune.parameter]]\nname = \"alpha\"\nstart = 1e12\n"),
       "alpha.start"},
      {"--controller lqr", "lqr"},
  };
  for (const auto& c : cases) {
    const auto r = run_command(run() + " " + c.args + tail);
    INFO(c.args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(c.needle));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
  CHECK_FALSE(std::filesystem::exists(report));
}

TEST_CASE("ermcsi-tune run --controller type2 stops up front unless --waive-osp", "[cli][tune]") {
  const auto r = run_command(run() + " --controller type2 --no-report");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("G_P is not OSP") && Catch::Contains("--waive-osp"));
}

TEST_CASE("ermcsi-tune run: tiny run with --json, report, checkpoint and --resume",
          "[cli][tune]") {
  const std::string dir = "/tmp/ermcsi-tune-run-cli/out";
  std::filesystem::remove_all(dir);
  const std::string cfg = write_temp("tiny.toml", kTiny);
  const std::string base = run() + " --config " + cfg + " --checkpoint " + dir + "/ck.jsonl";
  const auto a = run_command(base + " --json --report " + dir + "/t.md");
  INFO(a.err);
  REQUIRE(a.exit_code == 0);
  const auto j = nlohmann::json::parse(a.out);
  for (const char* k : {"best", "best_cost", "baseline_cost", "evaluations", "rejected",
                        "infeasible", "wall_seconds", "scenarios", "seed", "stages"})
    CHECK(j.contains(k));
  CHECK(j["best"].contains("d"));
  CHECK(j["evaluations"].get<long>() <= 6);
  CHECK(j["best_cost"].get<double>() <= j["baseline_cost"].get<double>());
  CHECK(j["scenarios"].size() == 2);
  CHECK(std::filesystem::exists(dir + "/t.md"));
  CHECK(std::filesystem::exists(dir + "/figures/t-cost-type1.svg"));
  // Resuming the complete checkpoint replays every evaluation and gives the same answer.
  const auto b = run_command(base + " --resume --json --no-report");
  REQUIRE(b.exit_code == 0);
  const auto k = nlohmann::json::parse(b.out);
  CHECK(k["computed"].get<long>() == 0);
  CHECK(k["replayed"].get<long>() == j["computed"].get<long>());
  CHECK(k["best"]["d"].get<double>() == j["best"]["d"].get<double>());
  CHECK(k["best_cost"].get<double>() == j["best_cost"].get<double>());
}

TEST_CASE("ermcsi-tune run: Ctrl-C stops with exit 130, keeps the checkpoint and a partial "
          "report, and --resume finishes the run", "[cli][tune]") {
  const std::string dir = "/tmp/ermcsi-tune-run-cli/sigint";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::string big = kTiny;
  big.replace(big.find("max_evals = 6"), 13, "max_evals = 80");
  const std::string cfg = write_temp("big.toml", big);
  const std::string ck = dir + "/ck.jsonl", md = dir + "/t.md";
  // SIGINT once the checkpoint holds two evaluations (a state, not a time, so the test does not
  // depend on machine speed); 120 s guard against a hang.
  const std::string script =
      "(" + run() + " --config " + cfg + " --checkpoint " + ck + " --report " + md +
      " & pid=$!; n=0; while [ \"$(cat " + ck + " 2>/dev/null | wc -l)\" -lt 2 ] && [ $n -lt 1200 ]; "
      "do sleep 0.1; n=$((n+1)); done; kill -INT $pid; wait $pid; echo $? > " + dir + "/rc)";
  const auto r = run_command("sh -c '" + script + "'");
  INFO(r.err);
  CHECK(ermcsi_test::slurp(dir + "/rc") == "130\n");
  REQUIRE(std::filesystem::exists(ck));
  CHECK(std::filesystem::exists(md));  // the partial report
  CHECK_THAT(ermcsi_test::slurp(md), Catch::Contains("nterrupted"));
  std::ifstream in(ck);
  long lines = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) ++lines;
  CHECK(lines >= 2);
  CHECK(lines < 80);
  // Nothing half-written next to the outputs.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    CHECK(e.path().filename().string().find(".tmp") == std::string::npos);
  // Resume: the saved evaluations are replayed, the rest computed, and the run completes.
  const auto b = run_command(run() + " --config " + cfg + " --checkpoint " + ck +
                             " --resume --json --no-report");
  INFO(b.err);
  REQUIRE(b.exit_code == 0);
  const auto k = nlohmann::json::parse(b.out);
  CHECK(k["replayed"].get<long>() >= 2);
}
