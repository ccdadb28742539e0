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
  // A URDF-like robot (not the paper arm) has no mass scale.
  CHECK_FALSE(perturbed_loop(c.nominal, false, v));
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
  s.requirements = {{"overshoot", 1.0}};
  CHECK(s.Validate().message().find("unknown metric") != std::string::npos);
  s = small_spec(2);
  s.controllers[1].name = s.controllers[0].name;
  CHECK(s.Validate().message().find("twice") != std::string::npos);
  s = small_spec(2);  // a noise seed on a noise-free scenario does not exist
  s.controllers = {controller("paper-normal", ControllerKind::kType1, 1.0)};
  CHECK(s.Validate().message().find("no observation noise") != std::string::npos);
  s = small_spec(2);
  s.paper_arm = false;
  CHECK(s.Validate().message().find("mass_scale") != std::string::npos);
  s = small_spec(2);
  s.uncertainties[0] = uniform(UncertainQuantity::kPayload, 0.0, 2e4);
  CHECK(s.Validate().message().find("payload") != std::string::npos);
}
