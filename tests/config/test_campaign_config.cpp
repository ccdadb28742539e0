// The campaign config: [campaign] parsing with defaults, and the replay file of a sample that
// `ermcsi-tune simulate --config` runs to bit-identical metrics (paper arm and URDF robot).
#include <catch2/catch.hpp>
#include <fstream>
#include <unistd.h>

#include "ermcsi/config/campaign_config.h"
#include "ermcsi/config/scenario_config.h"

using namespace ermcsi;

namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/ermcsi-test-cc-" + std::to_string(getpid()) + "-" + name;
  std::ofstream(path) << text;
  return path;
}

// Simulates sample `v` as the campaign does and through its replay TOML; the metrics must agree
// to the bit (the replay is the same closed loop, so any difference is a bug, not round-off).
void check_replay(const CampaignConfig& cfg, int k, const SampleValues& v) {
  auto loop = perturbed_loop(cfg.spec.controllers[k].nominal, cfg.spec.paper_arm, v);
  REQUIRE(loop);
  SimulatorOptions o = sample_simulator_options(cfg.spec.simulator, v);
  o.record_trajectory = false;
  auto direct = simulate(*loop, o);
  REQUIRE(direct);
  auto text = replay_toml(cfg, k, v, "test replay");
  REQUIRE(text);
  CHECK(text->rfind("# test replay\n", 0) == 0);
  SimulationConfig c;
  REQUIRE(apply_simulation_toml(*text, "replay.toml", &c).ok());
  auto spec = closed_loop_spec(c);
  REQUIRE(spec);
  c.simulator.record_trajectory = false;  // as `simulate --json` without --csv/--report
  auto replayed = simulate(*spec, c.simulator);
  REQUIRE(replayed);
  CHECK(replayed->termination == direct->termination);
  CHECK(replayed->metrics.iae == direct->metrics.iae);
  CHECK(replayed->metrics.peak_commanded_torque == direct->metrics.peak_commanded_torque);
  CHECK(replayed->metrics.max_sink_theta1 == direct->metrics.max_sink_theta1);
  CHECK(replayed->metrics.kf_norm_max == direct->metrics.kf_norm_max);
  CHECK(replayed->solver.steps == direct->solver.steps);
  CHECK(c.simulator.sample_rate == o.sample_rate);
  CHECK(spec->scenario.initial_theta == loop->scenario.initial_theta);
  CHECK(spec->robot.damping() == loop->robot.damping());
}

}  // namespace

TEST_CASE("campaign config: defaults for the paper arm, and [campaign] read strictly") {
  CampaignInputs in;
  in.scenario = "paper-noise";
  in.duration = 0.5;
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  CHECK(cfg->spec.samples == 64);
  CHECK(cfg->spec.sampling == SamplingMethod::kSobol);
  CHECK(cfg->spec.paper_arm);
  REQUIRE(cfg->spec.uncertainties.size() == 4);  // payload, mass, torque limits, noise seed
  CHECK(cfg->spec.uncertainties[0].distribution.upper == 2.0);  // 2 x the paper's 1 kg
  REQUIRE(cfg->spec.controllers.size() == 1);
  CHECK(cfg->spec.controllers[0].name == "type2");

  const std::string path = write_temp("c.toml",
      "[scenario]\nbase = \"paper-normal\"\nduration = 0.5\n"
      "[campaign]\nsamples = 3\nsampling = \"latin-hypercube\"\ncontrollers = [\"type1\", \"pid\"]\n"
      "[campaign.requirements]\niae = 0.01\n"
      "[campaign.uncertainty.payload]\ndistribution = \"choice\"\nvalues = [0.5, 1.5]\n");
  CampaignInputs file;
  file.config_path = path;
  auto c2 = load_campaign_config(file);
  REQUIRE(c2);
  CHECK(c2->spec.samples == 3);
  CHECK(c2->spec.controllers.size() == 2);
  CHECK(c2->spec.controllers[1].nominal.controller.kind == ControllerKind::kPid);
  CHECK(c2->spec.uncertainties.size() == 1);
  CHECK(c2->spec.requirements.size() == 1);
  CHECK(c2->spec.controllers[0].nominal.scenario.duration == 0.5);

  const std::string bad = write_temp("bad.toml", "[scenario]\nduration = 1\n[campaign]\nsampels = 3\n");
  CampaignInputs b;
  b.config_path = bad;
  auto e = load_campaign_config(b);
  REQUIRE_FALSE(e);
  CHECK(e.message().find(":4:1: unknown key 'campaign.sampels'") != std::string::npos);  // user's line
  std::remove(path.c_str());
  std::remove(bad.c_str());
}

TEST_CASE("replay TOML of a paper-arm sample simulates to the same metrics") {
  CampaignInputs in;
  in.scenario = "paper-noise";
  in.duration = 0.4;
  in.controllers = {"type1", "pid"};
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  SampleValues v;
  v.payload = 1.7341234567;
  v.mass_scale = 0.93333333333333;
  v.torque_limit_scale = 0.8123456789;
  v.noise_seed = 77;
  check_replay(*cfg, 0, v);
  check_replay(*cfg, 1, v);
}

TEST_CASE("replay TOML of a URDF-robot sample simulates to the same metrics") {
  CampaignInputs in;
  in.robot = std::string(ERMCSI_SOURCE_DIR) + "/robots/paper-two-link.urdf";
  in.duration = 0.4;
  in.controllers = {"type1"};
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  CHECK_FALSE(cfg->spec.paper_arm);
  for (const Uncertainty& u : cfg->spec.uncertainties)
    CHECK(u.quantity != UncertainQuantity::kMassScale);  // not for a URDF chain
  SampleValues v;
  v.payload = 0.61803398875;
  v.torque_limit_scale = 0.9;
  check_replay(*cfg, 0, v);
}

TEST_CASE("replay TOML reproduces link scales, damping, noise sigma, posture and sample rate") {
  CampaignInputs in;
  in.scenario = "paper-noise";
  in.duration = 0.4;
  in.controllers = {"type1", "pid"};
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  SampleValues v;
  v.payload = 0.377;
  v.mass_scale = 1.0312345;
  v.link_mass_scale[2] = 1.1712345;
  v.link_com_scale[1] = 0.9123456;
  v.link_inertia_scale[2] = 1.3456789;
  v.joint_damping[2] = 0.0456789;
  v.velocity_noise_sigma = 0.4567891;
  v.initial_theta_offset[1] = 0.0312345;
  v.sample_rate = 500;
  check_replay(*cfg, 0, v);
  check_replay(*cfg, 1, v);
}

TEST_CASE("replay TOML of a URDF sample carries the [robot] scale factors and damping") {
  CampaignInputs in;
  in.robot = std::string(ERMCSI_SOURCE_DIR) + "/robots/paper-two-link.urdf";
  in.duration = 0.4;
  in.controllers = {"type1"};
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  SampleValues v;
  v.payload = 0.61803398875;
  v.mass_scale = 0.95;
  v.link_mass_scale[1] = 1.1712345;
  v.link_com_scale[2] = 0.9123456;
  v.link_inertia_scale[1] = 1.3456789;
  v.joint_damping[1] = 0.0456789;
  v.initial_theta_offset[2] = -0.0312345;
  v.sample_rate = 1000;
  auto text = replay_toml(*cfg, 0, v, "urdf");
  REQUIRE(text);
  for (const char* key : {"mass_scale = [", "inertia_scale = [", "com_scale = [", "damping = ["})
    CHECK(text->find(key) != std::string::npos);
  check_replay(*cfg, 0, v);
}

TEST_CASE("[campaign.uncertainty] reads per-link arrays of tables and refuses a missing index") {
  const std::string ok = write_temp("links.toml",
      "[scenario]\nbase = \"paper-noise\"\nduration = 0.5\n"
      "[[campaign.uncertainty.link_mass_scale]]\nlink = 1\nlower = 0.9\nupper = 1.1\n"
      "[[campaign.uncertainty.link_mass_scale]]\nlink = 2\ndistribution = \"normal\"\n"
      "mean = 1\nsd = 0.05\n"
      "[campaign.uncertainty.joint_damping]\njoint = 2\nlower = 0\nupper = 0.2\n"
      "[campaign.uncertainty.sample_rate]\ndistribution = \"choice\"\nvalues = [0, 1000]\n");
  CampaignInputs in;
  in.config_path = ok;
  auto cfg = load_campaign_config(in);
  REQUIRE(cfg);
  REQUIRE(cfg->spec.uncertainties.size() == 4);
  CHECK(cfg->spec.uncertainties[0].name() == "joint_damping[2]");  // toml++ orders keys
  CHECK(cfg->spec.uncertainties[1].name() == "link_mass_scale[1]");
  CHECK(cfg->spec.uncertainties[2].name() == "link_mass_scale[2]");
  CHECK(cfg->spec.uncertainties[3].describe() == "sample_rate: choice(0, 1000)");
  const std::string missing = write_temp("nolink.toml",
      "[campaign.uncertainty.link_com_scale]\nlower = 0.9\nupper = 1.1\n");
  in.config_path = missing;
  auto bad = load_campaign_config(in);
  REQUIRE_FALSE(bad);
  CHECK(bad.message().find("campaign.uncertainty.link_com_scale.link: is required") !=
        std::string::npos);
  std::remove(ok.c_str());
  std::remove(missing.c_str());
}
