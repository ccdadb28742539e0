// [tune] TOML table → TuningConfig: defaults, every section read, and refusals naming the key.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "ermcsi/config/tuning_config.h"

using namespace ermcsi;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "ermcsi-tuning-config-test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST_CASE("the embedded default is type 1 over alpha, beta, d on the paper set", "[config][tune]") {
  const TuningConfig c = default_tuning_config();
  CHECK(c.problem.Validate().ok());
  CHECK(c.run.Validate().ok());
  CHECK(c.problem.controller == ControllerKind::kType1);
  REQUIRE(c.problem.parameters.size() == 3);
  CHECK(c.problem.parameters[0].name == "alpha");
  CHECK(c.problem.parameters[0].scale == ParameterScale::kLog);
  CHECK(c.problem.parameters[2].name == "d");
  CHECK(c.problem.parameters[2].scale == ParameterScale::kLinear);
  // Full-length paper runs with a payload variant; the noise runs are held out for validation.
  bool noise = false, payload = false, held_out_noise = false;
  for (const auto& s : c.problem.scenarios) {
    noise = noise || s.scenario == "paper-noise";
    CHECK_FALSE(s.duration.has_value());
    for (const auto& v : s.variants) payload = payload || v.payload.has_value();
  }
  for (const auto& s : c.run.validation) held_out_noise = held_out_noise || s.scenario == "paper-noise";
  CHECK_FALSE(noise);
  CHECK(held_out_noise);
  CHECK(payload);
  // The cost adds the joints' IAE; the sink is a requirement, not a weight.
  CHECK(c.problem.weights.iae_form == IaeForm::kSum);
  REQUIRE(c.problem.requirements.size() == 1);
  CHECK(c.problem.requirements[0].kind == RequirementKind::kSink);
  CHECK_FALSE(c.problem.requirements[0].bound.has_value());
  CHECK(c.run.pid_baseline);
  // An empty file is the default.
  auto e = load_tuning_config(write_temp("empty.toml", ""));
  REQUIRE(e.ok());
  CHECK(e->problem.parameters.size() == 3);
}

TEST_CASE("every [tune] section is read", "[config][tune]") {
  auto c = load_tuning_config(write_temp("full.toml", R"(
[tune]
controller = "type2"
waive_osp = true
pid_baseline = false
validation = false
step_responses = false
max_steps_factor = 8
[tune.base]
gamma = 0.02
[[tune.parameter]]
name = "gamma"
lower = 0.002
upper = 0.05
[[tune.parameter]]
name = "d"
lower = 0.6
upper = 1.8
start = 1.2
[[tune.scenario]]
name = "paper-strict"
duration = 2.5
aggregation = "worst"
weight = 2
[[tune.scenario.variant]]
name = "light"
payload = 0.5
[[tune.scenario.variant]]
name = "weak"
torque_scale = 0.9
noise_seed = 7
[tune.cost]
iae = 1
sink = 0.5
[tune.optimizer]
global = "GN_CRS2_LM"
local = "LN_SBPLX"
refine = "ridders"
max_evals = 40
seed = 9
threads = 1
)"));
  REQUIRE(c.ok());
  const auto& p = c->problem;
  CHECK(p.controller == ControllerKind::kType2);
  CHECK(p.waive_osp);
  CHECK(p.max_steps_factor == 8);
  CHECK(p.base.filters.gamma == 0.02);
  REQUIRE(p.parameters.size() == 2);
  CHECK(p.parameters[0].start == 0.02);  // from [tune.base]
  CHECK(p.parameters[0].scale == ParameterScale::kLog);
  CHECK(p.parameters[1].start == 1.2);
  REQUIRE(p.scenarios.size() == 1);
  CHECK(*p.scenarios[0].duration == 2.5);
  CHECK(p.scenarios[0].aggregation == Aggregation::kWorst);
  REQUIRE(p.scenarios[0].variants.size() == 2);
  CHECK(*p.scenarios[0].variants[0].payload == 0.5);
  CHECK(*p.scenarios[0].variants[1].torque_scale == 0.9);
  CHECK(*p.scenarios[0].variants[1].noise_seed == 7);
  CHECK(p.weights.sink == 0.5);
  CHECK_FALSE(c->run.pid_baseline);
  CHECK(c->run.validation.empty());
  CHECK(c->run.step_scenarios.empty());
  CHECK(c->run.optimizer.global == GlobalAlgorithm::kCrs2Lm);
  CHECK(c->run.optimizer.local == LocalAlgorithm::kSbplx);
  CHECK(c->run.optimizer.refine == RefineMethod::kRidders);
  CHECK(c->run.optimizer.max_evals == 40);
  CHECK(c->run.optimizer.seed == 9);
}

TEST_CASE("bad [tune] files are refused with the key named", "[config][tune]") {
  auto msg = [](const std::string& name, const std::string& text) {
    auto c = load_tuning_config(write_temp(name, text));
    REQUIRE_FALSE(c.ok());
    CHECK(c.error().code == ErrorCode::kInvalidInput);
    return c.message();
  };
  CHECK_THAT(msg("typo.toml", "[tune.optimizer]\nmax_eval = 3\n"), Catch::Contains("max_eval"));
  CHECK_THAT(msg("param.toml", "[[tune.parameter]]\nname = \"zeta\"\n"),
             Catch::Contains("unknown parameter 'zeta'"));
  CHECK_THAT(msg("inverted.toml", "[[tune.parameter]]\nname = \"d\"\nlower = 1.5\nupper = 0.9\n"),
             Catch::Contains("d.upper"));
  CHECK_THAT(msg("start.toml", "[[tune.parameter]]\nname = \"beta\"\nstart = 1e12\n"),
             Catch::Contains("beta.start"));
  CHECK_THAT(msg("budget.toml", "[tune.optimizer]\nmax_evals = 0\n"), Catch::Contains("max_evals"));
  CHECK_THAT(msg("alg.toml", "[tune.optimizer]\nglobal = \"GN_FOO\"\n"), Catch::Contains("GN_FOO"));
  CHECK_THAT(msg("scen.toml", "[[tune.scenario]]\nname = \"paper-strikt\"\n"),
             Catch::Contains("paper-strikt"));
  CHECK_THAT(msg("agg.toml", "[[tune.scenario]]\nname = \"paper-strict\"\naggregation = \"max\"\n"),
             Catch::Contains("aggregation"));
  CHECK_THAT(msg("ctrl.toml", "[tune]\ncontroller = \"lqr\"\n"), Catch::Contains("lqr"));
}

TEST_CASE("requirements and the cost form come from [tune.cost] and [[tune.requirement]]",
          "[config][tune]") {
  auto c = load_tuning_config(write_temp("req.toml", R"([tune]
[tune.cost]
iae_form = "sum"
joint_weights = [1, 0.5]
[[tune.requirement]]
kind = "peak_torque"
joint = 2
bound = 9.5
[[tune.requirement]]
kind = "sink"
bound = "reference"
floor = 0.01
[[tune.requirement]]
kind = "settling_time"
bound = 1.2
settling_band = 0.05
scenario = "paper-strict"
)"));
  INFO((c.ok() ? std::string() : c.message()));
  REQUIRE(c.ok());
  CHECK(c->problem.weights.joint_weights == std::vector<double>{1, 0.5});
  REQUIRE(c->problem.requirements.size() == 3);
  const auto& r = c->problem.requirements;
  CHECK(r[0].kind == RequirementKind::kPeakTorque);
  CHECK(r[0].joint == 2);
  CHECK(*r[0].bound == 9.5);
  CHECK_FALSE(r[1].bound.has_value());
  CHECK(r[1].floor == 0.01);
  CHECK(r[2].settling_band == 0.05);
  CHECK(r[2].scenario == "paper-strict");
  // An empty list means no requirement at all.
  auto none = load_tuning_config(write_temp("none.toml", "[tune]\nrequirement = []\n"));
  REQUIRE(none.ok());
  CHECK(none->problem.requirements.empty());
  auto bad = load_tuning_config(write_temp("bad.toml", "[tune]\n[[tune.requirement]]\nkind = \"sink\"\nbound = \"refrence\"\n"));
  REQUIRE_FALSE(bad.ok());
  CHECK_THAT(bad.message(), Catch::Contains("refrence") && Catch::Contains("reference"));
}

TEST_CASE("a refusal that names the file stays one line when the file name has a newline",
          "[config][tune]") {
  // The simulator's rtol is checked by the problem, under a name that is no key of [tune]:
  // the error is prefixed by the path instead, which here holds a newline.
  auto c = load_tuning_config(write_temp("new\nline.toml", "[tune.simulator]\nrtol = -1\n"));
  REQUIRE_FALSE(c.ok());
  INFO(c.message());
  CHECK(c.error().code == ErrorCode::kInvalidInput);
  CHECK(c.message().find('\n') == std::string::npos);
  CHECK_THAT(c.message(), Catch::Contains("new\\nline.toml"));
}
