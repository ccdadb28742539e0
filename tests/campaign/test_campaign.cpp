// run_campaign: perturbation of the closed loop, determinism across thread counts, resume from a
// truncated results file, statistics consistent with the records, and refused input.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>

#include "ermcsi/campaign/campaign.h"
#include "ermcsi/campaign/results_file.h"
#include "ermcsi/core/interrupt.h"
#include "campaign/task_runner.h"

using namespace ermcsi;

namespace {

CampaignController controller(const std::string& scenario, ControllerKind kind, double duration) {
  auto sc = builtin_scenario(scenario);
  REQUIRE(sc);
  sc->duration = duration;
  auto loop = paper_closed_loop(*sc, ControllerSpec::paper(kind));
  REQUIRE(loop);
  return {to_string(kind), *loop, to_string(kind) + " on " + scenario};
}

Uncertainty uniform(UncertainQuantity q, double lo, double hi) {
  Uncertainty u;
  u.quantity = q;
  u.distribution.lower = lo;
  u.distribution.upper = hi;
  return u;
}

// A small campaign: paper-noise for 1 s, type 1 and PID, all four default quantities.
CampaignSpec small_spec(long n) {
  CampaignSpec s;
  s.controllers = {controller("paper-noise", ControllerKind::kType1, 1.0),
                   controller("paper-noise", ControllerKind::kPid, 1.0)};
  s.uncertainties = {uniform(UncertainQuantity::kPayload, 0.0, 2.0),
                     uniform(UncertainQuantity::kMassScale, 0.9, 1.1),
                     uniform(UncertainQuantity::kTorqueLimitScale, 0.8, 1.0)};
  Uncertainty seed;
  seed.quantity = UncertainQuantity::kNoiseSeed;
  seed.first_seed = 5;
  s.uncertainties.push_back(seed);
  s.requirements = {{"iae", 1e-3}};
  s.samples = n;
  return s;
}

std::string temp_path(const std::string& name) {
  return "/tmp/ermcsi-test-campaign-" + std::to_string(getpid()) + "-" + name;
}

}  // namespace

TEST_CASE("perturbed_loop scales masses, inertias and limits and sets payload and seed") {
  const CampaignController c = controller("paper-noise", ControllerKind::kType1, 1.0);
  SampleValues v;
  v.payload = 0.25;
  v.mass_scale = 1.1;
  v.torque_limit_scale = 0.5;
  v.noise_seed = 42;
  auto p = perturbed_loop(c.nominal, true, v);
  REQUIRE(p);
  CHECK(p->scenario.arm.payload == 0.25);
  CHECK(p->scenario.arm.mass[1] == 2.0 * 1.1);
  CHECK(p->scenario.arm.inertia[0] == 0.03 * 1.1);
  CHECK(p->scenario.torque_limits == std::vector<double>{15.0, 5.5});
  CHECK(p->scenario.noise.seed == 42u);
  CHECK(p->robot.payload() == 0.25);
  // The robot really changed: the gravity torque of joint 2 at θ = 0 is (m2 r2 + m3 l2) g.
  const Eigen::VectorXd g = p->robot.gravity(Eigen::VectorXd::Zero(2));
  CHECK(g[1] == Approx((2.2 * 0.1 + 0.25 * 0.2) * 9.81).epsilon(1e-12));
  // A second method: the robot perturbed as any RobotModel (InertialScales, scenario payload)
  // has the dynamics of the rebuilt paper arm (round-off apart: the closed form again).
  auto q = perturbed_loop(c.nominal, false, v);
  REQUIRE(q);
  CHECK(q->scenario.payload == 0.25);
  auto carried = q->robot.with_payload(0.25);
  REQUIRE(carried);
  const Eigen::VectorXd th = Eigen::Vector2d(0.3, -0.7);
  CHECK((carried->mass_matrix(th) - p->robot.mass_matrix(th)).norm() <= 1e-14);
  CHECK((carried->gravity(th) - p->robot.gravity(th)).norm() <= 1e-13);
}

TEST_CASE("perturbed_loop applies link inertial scales, damping, noise sigma and posture") {
  const CampaignController c = controller("paper-noise", ControllerKind::kType1, 1.0);
  SampleValues v;
  v.link_mass_scale[2] = 1.2;
  v.link_com_scale[1] = 0.9;
  v.link_inertia_scale[2] = 1.5;
  v.joint_damping[1] = 0.3;
  v.velocity_noise_sigma = 0.1;
  v.initial_theta_offset[2] = -0.05;
  v.sample_rate = 500;
  auto p = perturbed_loop(c.nominal, true, v);
  REQUIRE(p);
  const ArmParameters& a = p->scenario.arm;
  CHECK(a.mass == std::vector<double>{3.0, 2.0 * 1.2});
  CHECK(a.com == std::vector<double>{0.1 * 0.9, 0.1});
  CHECK(a.inertia == std::vector<double>{0.03, 0.02 * 1.5});
  CHECK(a.viscous_friction == std::vector<double>{0.3, 0.0});
  CHECK(p->robot.damping() == std::vector<double>{0.3, 0.0});
  CHECK(p->scenario.noise.velocity_sigma == 0.1);
  CHECK(p->scenario.initial_theta == std::vector<double>{0.0, -0.05});
  CHECK(sample_simulator_options(SimulatorOptions{}, v).sample_rate == 500);
  // The plant changed: joint 2's gravity torque at θ = 0 is (m2 r2 + m3 l2) g with m2 = 2.4.
  CHECK(p->robot.gravity(Eigen::VectorXd::Zero(2))[1] ==
        Approx((2.4 * 0.1 + 1.0 * 0.2) * 9.81).epsilon(1e-12));
  // Damping: at rest the acceleration of joint 1 with θ̇1 = 1 drops by M⁻¹ (0.3, 0).
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(2), dq = Eigen::Vector2d(1.0, 0.0);
  const Eigen::VectorXd tau = Eigen::Vector2d(5.0, 1.0);
  auto undamped = p->robot.with_damping({0.0, 0.0});
  REQUIRE(undamped);
  const Eigen::VectorXd diff =
      undamped->acceleration(q0, dq, tau) - p->robot.acceleration(q0, dq, tau);
  const Eigen::VectorXd expect = p->robot.mass_matrix(q0).inverse() * Eigen::Vector2d(0.3, 0.0);
  CHECK((diff - expect).norm() <= 1e-12 * expect.norm());
  // Values that do not exist for the model.
  SampleValues bad;
  bad.link_mass_scale[3] = 1.1;
  CHECK(perturbed_loop(c.nominal, true, bad).message().find("link_mass_scale[3]") !=
        std::string::npos);
  const CampaignController quiet = controller("paper-normal", ControllerKind::kType1, 1.0);
  SampleValues sigma;
  sigma.velocity_noise_sigma = 0.1;
  CHECK(perturbed_loop(quiet.nominal, true, sigma).message().find("velocity_noise_sigma") !=
        std::string::npos);
}

TEST_CASE("the new quantities are sampled, recorded and read back from the results file") {
  CampaignSpec s = small_spec(3);
  s.uncertainties.clear();
  Uncertainty link = uniform(UncertainQuantity::kLinkMassScale, 0.8, 1.2);
  link.index = 2;
  Uncertainty damping = uniform(UncertainQuantity::kJointDamping, 0.0, 0.5);
  damping.index = 1;
  Uncertainty offset = uniform(UncertainQuantity::kInitialThetaOffset, -0.1, 0.1);
  offset.index = 2;
  Uncertainty rate;
  rate.quantity = UncertainQuantity::kSampleRate;
  rate.distribution.kind = Distribution::Kind::kChoice;
  rate.distribution.values = {0.0, 500.0, 1000.0};
  s.uncertainties = {link, damping, offset, rate,
                     uniform(UncertainQuantity::kVelocityNoiseSigma, 0.3, 0.7)};
  REQUIRE(s.Validate().ok());
  auto values = campaign_samples(s);
  REQUIRE(values);
  for (const SampleValues& v : *values) {
    REQUIRE(v.link_mass_scale.count(2));
    CHECK(v.link_mass_scale.at(2) >= 0.8);
    CHECK(v.link_mass_scale.at(2) <= 1.2);
    REQUIRE(v.sample_rate);
    CHECK((*v.sample_rate == 0.0 || *v.sample_rate == 500.0 || *v.sample_rate == 1000.0));
  }
  SampleRecord r;
  r.values = (*values)[1];
  r.values.noise_seed = 9;
  r.metrics.assign(sample_metric_names().size(), 0.5);
  auto back = parse_results_record(results_record_line(r, "type1"), {"type1"});
  REQUIRE(back);
  CHECK(back->values.named() == r.values.named());
  CHECK(back->values.noise_seed == 9u);
  CHECK(s.uncertainties[0].describe() == "link_mass_scale[2]: uniform(0.8, 1.2)");
}

TEST_CASE("new uncertain quantities with invalid parameters are refused naming the field") {
  const auto refused = [](CampaignSpec s, const Uncertainty& u, const std::string& what) {
    s.uncertainties = {u};
    const Status st = s.Validate();
    INFO(st.message());
    CHECK_FALSE(st.ok());
    CHECK(st.message().find(what) != std::string::npos);
  };
  const CampaignSpec s = small_spec(2);
  Uncertainty u = uniform(UncertainQuantity::kLinkMassScale, 0.0, 1.0);
  u.index = 1;
  refused(s, u, "campaign.uncertainty.link_mass_scale[1]: uniform(0, 1) reaches 0");
  u = uniform(UncertainQuantity::kLinkComScale, 0.9, 1.1);
  u.index = 3;  // the paper arm has 2 links
  refused(s, u, "campaign.uncertainty.link_com_scale[3]: link 3 does not exist");
  u = uniform(UncertainQuantity::kLinkInertiaScale, 0.9, 1.1);
  u.index = 0;
  refused(s, u, "link_inertia_scale.link: 0 is out of range");
  u = uniform(UncertainQuantity::kJointDamping, -0.1, 1.0);
  u.index = 2;
  refused(s, u, "campaign.uncertainty.joint_damping[2]: uniform(-0.1, 1) reaches [-0.1, 1] N m s/rad");
  u = uniform(UncertainQuantity::kInitialThetaOffset, -4.0, 0.0);
  u.index = 1;
  refused(s, u, "initial_theta_offset[1]");
  u = uniform(UncertainQuantity::kVelocityNoiseSigma, 0.5, 0.4);
  refused(s, u, "lower = 0.5 is above upper = 0.4");
  u = uniform(UncertainQuantity::kPositionNoiseSigma, 0.0, 0.01);  // paper-noise: velocity only
  refused(s, u, "position_noise_sigma: scenario 'paper-noise' has no position noise");
  u.quantity = UncertainQuantity::kVelocityNoiseSigma;
  u.distribution.kind = Distribution::Kind::kNormal;
  u.distribution.mean = 0.5;
  u.distribution.sd = -1;
  refused(s, u, "velocity_noise_sigma.sd");
  u = uniform(UncertainQuantity::kSampleRate, 100.0, 1000.0);
  refused(s, u, "sample_rate: must be distribution = \"choice\"");
  u.distribution.kind = Distribution::Kind::kChoice;
  u.distribution.values = {1000.0, 300.7};  // 300.7 Hz x 1 s is not an integer
  refused(s, u, "campaign.uncertainty.sample_rate.values[2]: 300.7 Hz does not divide");
  u.distribution.values = {-5.0};
  refused(s, u, "sample_rate");
  CampaignSpec quiet = s;
  quiet.controllers = {controller("paper-normal", ControllerKind::kType1, 1.0)};
  refused(quiet, uniform(UncertainQuantity::kVelocityNoiseSigma, 0.1, 0.2),
          "has no velocity noise");
}

TEST_CASE("a campaign gives the same records and statistics on 1 and 2 threads") {
  const CampaignSpec spec = small_spec(6);
  CampaignOptions one, two;
  two.threads = 2;
  auto a = run_campaign(spec, one);
  auto b = run_campaign(spec, two);
  REQUIRE(a);
  REQUIRE(b);
  REQUIRE(a->records.size() == 12);
  REQUIRE(b->records.size() == 12);
  for (size_t i = 0; i < a->records.size(); ++i) {
    CHECK(a->records[i].sample == b->records[i].sample);
    CHECK(a->records[i].metrics == b->records[i].metrics);  // bit for bit
  }
  CHECK_FALSE(a->partial);
  // The statistics come from the records: the mean of iae over the completed type-1 samples.
  const ControllerResult& c = a->controllers[0];
  std::vector<double> iae;
  for (const SampleRecord& r : a->records)
    if (r.controller == 0 && r.termination == Termination::kCompleted) iae.push_back(r.metrics[0]);
  REQUIRE(c.metrics[0].metric == "iae");
  CHECK(c.metrics[0].summary.n == static_cast<long>(iae.size()));
  CHECK(c.metrics[0].summary.mean.value ==
        Approx(std::accumulate(iae.begin(), iae.end(), 0.0) / iae.size()).epsilon(1e-14));
  CHECK(c.metrics[0].worst_value == *std::max_element(iae.begin(), iae.end()));
  CHECK(c.metrics[0].summary.q50.value == b->controllers[0].metrics[0].summary.q50.value);
  CHECK(c.metrics[0].summary.q95.upper == b->controllers[0].metrics[0].summary.q95.upper);
  // PID has no adaptive gains: no gain metrics for it; and one paired difference per shared metric.
  CHECK(a->controllers[1].metrics.size() == sample_metric_names().size() - 2);
  CHECK(a->differences.size() == sample_metric_names().size() - 2);
  // The stepinfo metrics are there (the paper's square-wave reference has steps).
  const int settle = sample_metric_index("settling_time");
  REQUIRE(settle >= 0);
  CHECK(a->records[0].metrics[settle] > 0.0);
  CHECK(a->records[0].metrics[settle] <= 1.0);
  // Distinct noise seeds per sample: first_seed + i.
  CHECK(a->records[0].values.noise_seed == 5u);
  CHECK(a->records[10].values.noise_seed == 10u);
}

TEST_CASE("a campaign resumed from a truncated results file ends with the same statistics") {
  const CampaignSpec spec = small_spec(4);
  const std::string path = temp_path("resume.jsonl");
  CampaignOptions o;
  o.results_path = path;
  auto full = run_campaign(spec, o);
  REQUIRE(full);
  // Keep the header and three records, plus half a line (a process killed while writing).
  std::ifstream in(path);
  std::string line, kept;
  for (int i = 0; i < 4 && std::getline(in, line); ++i) kept += line + "\n";
  std::getline(in, line);
  kept += line.substr(0, line.size() / 2);
  in.close();
  std::ofstream(path, std::ios::trunc) << kept;
  o.resume = true;
  auto resumed = run_campaign(spec, o);
  REQUIRE(resumed);
  CHECK(resumed->resumed == 3);
  REQUIRE(resumed->records.size() == full->records.size());
  for (size_t i = 0; i < full->records.size(); ++i)
    CHECK(resumed->records[i].metrics == full->records[i].metrics);
  CHECK(resumed->controllers[1].metrics[3].summary.q95.lower ==
        full->controllers[1].metrics[3].summary.q95.lower);
  // A changed campaign is refused, naming the field.
  CampaignSpec changed = spec;
  changed.samples = 5;
  auto refused = run_campaign(changed, o);
  REQUIRE_FALSE(refused);
  CHECK(refused.message().find("samples") != std::string::npos);
  std::remove(path.c_str());
}

TEST_CASE("an interrupted campaign is a partial result over the finished samples") {
  const CampaignSpec spec = small_spec(3);
  request_interrupt();
  CampaignOptions o;
  auto r = run_campaign(spec, o);
  clear_interrupt();
  REQUIRE(r);
  CHECK(r->partial);
  CHECK(r->stop_reason == "interrupted");
  CHECK(r->finished == 0);
  CHECK(r->controllers[0].metrics[0].summary.n == 0);
}

TEST_CASE("campaign specs that cannot run are refused naming the field") {
  CampaignSpec s = small_spec(0);
  CHECK(s.Validate().message().find("samples") != std::string::npos);
  s = small_spec(2);
  s.requirements = {{"iae", std::nan("")}};
  CHECK(s.Validate().message().find("campaign.requirements.iae") != std::string::npos);
  s = small_spec(2);
  s.requirements = {{"bandwidth", 1.0}};
  CHECK(s.Validate().message().find("unknown metric") != std::string::npos);
  s = small_spec(2);
  s.controllers[1].name = s.controllers[0].name;
  CHECK(s.Validate().message().find("twice") != std::string::npos);
  s = small_spec(2);  // a noise seed on a noise-free scenario does not exist
  s.controllers = {controller("paper-normal", ControllerKind::kType1, 1.0)};
  CHECK(s.Validate().message().find("no observation noise") != std::string::npos);
  s = small_spec(2);  // any robot takes a mass scale (RobotModel::with_inertial_scales)
  s.paper_arm = false;
  CHECK(s.Validate().ok());
  s = small_spec(2);
  s.uncertainties[0] = uniform(UncertainQuantity::kPayload, 0.0, 2e4);
  CHECK(s.Validate().message().find("payload") != std::string::npos);
}

TEST_CASE("the task queue serves the controller with the costliest finished tasks first") {
  // Tasks 0..7 of 2 controllers: group 0 = {0, 2, 4, 6}, group 1 = {1, 3, 5, 7}.
  detail::TaskQueue q({0, 1, 2, 3, 4, 5, 6, 7}, 2);
  CHECK(q.take() == 0);  // nothing started: the first group, then the other
  CHECK(q.take() == 1);
  q.finished(1, 4.0);    // controller 1 measured; controller 0 started, unmeasured: unknown first
  CHECK(q.take() == 2);
  q.finished(0, 1.0);
  q.finished(2, 1.0);    // controller 0 costs 1 s a task, controller 1 costs 4 s
  CHECK(q.take() == 3);
  CHECK(q.take() == 5);
  CHECK(q.take() == 7);
  CHECK(q.take() == 4);  // controller 1 exhausted: the cheap ones fill the tail
  CHECK(q.take() == 6);
  CHECK(q.take() == -1);
}
