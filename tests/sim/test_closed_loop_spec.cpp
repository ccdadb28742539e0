// The simulator runs what the earlier stages produced: the robot, the design and the controller
// of a ClosedLoopSpec, with no re-derivation; sizes are checked; the closed-loop Jacobian is
// checked against differences of the right-hand side.
#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "ermcsi/core/limits.h"
#include "ermcsi/robot/urdf_robot.h"
#include "ermcsi/sim/simulator.h"
#include "sim/closed_loop.h"

using namespace ermcsi;

namespace {

Scenario cut(const std::string& name, double duration) {
  auto s = builtin_scenario(name);
  REQUIRE(s.ok());
  s->duration = duration;
  return *s;
}

ClosedLoopSpec paper_spec(const std::string& scenario, double duration, ControllerKind kind) {
  auto spec = paper_closed_loop(cut(scenario, duration), ControllerSpec::paper(kind));
  REQUIRE(spec.ok());
  return *spec;
}

// Largest relative difference between ClosedLoopRun::jacobian and central differences of rhs,
// scaled per entry by max(1, |J_ij|).
double jacobian_mismatch(const ClosedLoopSpec& spec, double t, const std::vector<double>& y) {
  SimulatorOptions opt;
  auto model = ClosedLoopModel::build(spec, opt);
  REQUIRE(model.ok());
  ClosedLoopRun run(*model);
  const int n = model->ny;
  run.begin_segment(0.0, spec.scenario.duration, y.data());
  Eigen::MatrixXd J(n, n);
  run.jacobian(t, y.data(), Eigen::Map<Eigen::MatrixXd>(J.data(), n, n));
  std::vector<double> yp = y, fp(static_cast<size_t>(n)), fm(static_cast<size_t>(n));
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const size_t K = static_cast<size_t>(k);
    const double h = 1e-6 * std::max(1.0, std::abs(y[K]));
    yp[K] = y[K] + h;
    run.rhs(t, yp.data(), fp.data());
    yp[K] = y[K] - h;
    run.rhs(t, yp.data(), fm.data());
    yp[K] = y[K];
    for (int i = 0; i < n; ++i) {
      const double fd = (fp[static_cast<size_t>(i)] - fm[static_cast<size_t>(i)]) / (2.0 * h);
      worst = std::max(worst, std::abs(fd - J(i, k)) / std::max(1.0, std::abs(J(i, k))));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("simulate runs the design it is given, not one it derives", "[sim][closed-loop]") {
  // The paper-strict-slow run (t_s = 0.35 s) equals paper-strict with a hand-made design for
  // t_s = 0.35 s: the simulator takes the design's A_bar, B_bar and C_E as they are.
  SimulatorOptions opt;
  opt.record_trajectory = false;
  auto slow = simulate_paper(cut("paper-strict-slow", 2.0),
                             ControllerSpec::paper(ControllerKind::kType1), opt);
  REQUIRE(slow.ok());
  ClosedLoopSpec spec = paper_spec("paper-strict", 2.0, ControllerKind::kType1);
  auto design = synthesize(DesignOptions::paper(2, 0.35, 1.0, 1.0));
  REQUIRE(design.ok());
  spec.design = *design;
  auto mine = simulate(spec, opt);
  REQUIRE(mine.ok());
  CHECK(mine->metrics.iae == slow->metrics.iae);  // bit for bit: the same computation
  // Another Q gives another C_E, and so another run.
  DesignOptions other = DesignOptions::paper(2, 0.35, 1.0, 1.0);
  other.q = QChoice::kIdentity;
  auto d2 = synthesize(other);
  REQUIRE(d2.ok());
  spec.design = *d2;
  auto changed = simulate(spec, opt);
  REQUIRE(changed.ok());
  CHECK(std::abs(changed->metrics.iae[0] - slow->metrics.iae[0]) > 1e-6 * slow->metrics.iae[0]);
}

TEST_CASE("a spec whose parts do not fit is refused naming the field", "[sim][closed-loop]") {
  ClosedLoopSpec spec = paper_spec("paper-normal", 1.0, ControllerKind::kType1);
  auto three = synthesize(DesignOptions::paper(3));
  REQUIRE(three.ok());
  ClosedLoopSpec bad = spec;
  bad.design = *three;
  auto r = simulate(bad, SimulatorOptions{});
  REQUIRE_FALSE(r.ok());
  CHECK(r.error().code == ErrorCode::kInvalidInput);
  CHECK(r.message().find("design.dof") == 0);

  DesignOptions third = DesignOptions::paper(2);
  third.model.order = 3;
  third.q = QChoice::kIdentity;
  third.model.joints = {JointModelSpec{std::nullopt, std::nullopt, 1.0, {1.0, 6.0, 11.0, 6.0}}};
  auto d3 = synthesize(third);
  REQUIRE(d3.ok());
  bad = spec;
  bad.design = *d3;
  r = simulate(bad, SimulatorOptions{});
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find("design.order") == 0);

  bad = spec;
  bad.scenario.torque_limits = {10.0, 10.0, 10.0};
  r = simulate(bad, SimulatorOptions{});
  REQUIRE_FALSE(r.ok());
  CHECK(r.message().find("torque_limits") == 0);
}

TEST_CASE("closed-loop Jacobian matches central differences of the right-hand side",
          "[sim][closed-loop]") {
  // At a state off the grid (saturation inactive so the torque map is smooth): every block,
  // the arm rows by differences of the forward dynamics and the controller rows analytic.
  // Tolerance 1e-5 relative: central differences with h = 1e-6 carry O(h²) truncation and
  // O(ε|f|/h) rounding (scaled by max(1, |J|)). Moderate adaptation weights keep |f| small
  // enough for the differences to resolve every entry (with α = 1e7, β = 1e9 the rounding
  // term alone reaches 1e-2); the structure of J is the same.
  for (ControllerKind kind : {ControllerKind::kType1, ControllerKind::kType2,
                              ControllerKind::kPid, ControllerKind::kMcs, ControllerKind::kErMcsi,
                              ControllerKind::kMrac}) {
    ClosedLoopSpec spec = paper_spec("paper-normal", 1.0, kind);
    spec.controller.filters.alpha = 3.0;
    spec.controller.filters.beta = 5.0;
    spec.controller.filters.gamma = 0.3;
    spec.controller.mrac.alpha = 3.0;
    spec.controller.mrac.beta = 5.0;
    spec.scenario.torque_limits = {1e9, 1e9};
    auto model = ClosedLoopModel::build(spec, SimulatorOptions{});
    REQUIRE(model.ok());
    std::vector<double> y(static_cast<size_t>(model->ny));
    for (size_t i = 0; i < y.size(); ++i) y[i] = 0.01 * std::sin(1.0 + 0.7 * static_cast<double>(i));
    INFO(to_string(kind));
    CHECK(jacobian_mismatch(spec, 0.3, y) < 1e-5);
  }
}

TEST_CASE("a planar arm at the link limit (kMaxLinks) simulates", "[sim][closed-loop]") {
  Scenario sc = cut("paper-normal", 0.2);
  const size_t n = static_cast<size_t>(limits::kMaxLinks);
  sc.arm.length.assign(n, 0.1);
  sc.arm.com.assign(n, 0.05);
  sc.arm.mass.assign(n, 0.5);
  sc.arm.inertia.assign(n, 0.001);
  sc.torque_limits.assign(n, 50.0);
  JointReference j;
  sc.reference.joints.assign(n, j);
  auto r = simulate_paper(sc, ControllerSpec::paper(ControllerKind::kType1), SimulatorOptions{});
  REQUIRE(r.ok());
  CHECK(r->completed());
  CHECK(static_cast<size_t>(r->metrics.iae.size()) == n);
  for (double v : r->metrics.iae) CHECK(std::isfinite(v));
}

TEST_CASE("the paper's arm from its URDF (KDL) runs the 20 s closed loop of the closed form",
          "[sim][closed-loop][urdf]") {
  // M, g and C agree to ~1e-15 (tests/robot); over 20 s of type 1 on paper-normal the two
  // models must give the same θ(t) up to the integration error, which the default tolerances
  // keep below 1e-6 rad against a 100x tighter run (test_simulator.cpp). Different rounding
  // in the dynamics changes the step sequence, so bit equality is not expected.
  ChainOptions chain;
  chain.payload = 1.0;  // the paper's m_3
  auto urdf = load_urdf(std::string(ERMCSI_SOURCE_DIR) + "/robots/paper-two-link.urdf", chain);
  REQUIRE(urdf.ok());
  ClosedLoopSpec closed = paper_spec("paper-normal", 20.0, ControllerKind::kType1);
  ClosedLoopSpec kdl = closed;
  kdl.robot = *urdf;
  SimulatorOptions opt;
  auto a = simulate(closed, opt), b = simulate(kdl, opt);
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  REQUIRE(a->completed());
  REQUIRE(b->completed());
  REQUIRE(a->trajectory.t.size() == b->trajectory.t.size());
  double e = 0.0;
  for (size_t k = 0; k < a->trajectory.t.size(); ++k)
    e = std::max(e, (a->trajectory.theta[k] - b->trajectory.theta[k]).cwiseAbs().maxCoeff());
  CHECK(e < 1e-6);
  CHECK(std::abs(a->metrics.iae[0] - b->metrics.iae[0]) < 1e-6 * a->metrics.iae[0]);
}

namespace {

// A serial chain of `n` revolute links about alternating axes, 0.1 m and 0.2 kg each.
std::string chain_urdf(int n) {
  std::string s = "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n  <link name=\"l0\"/>\n";
  for (int i = 1; i <= n; ++i)
    s += fmt::format(
        "  <joint name=\"j{0}\" type=\"revolute\"><parent link=\"l{1}\"/><child link=\"l{0}\"/>"
        "<origin xyz=\"{2} 0 0\"/><axis xyz=\"0 {3} {4}\"/>"
        "<limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"5\"/></joint>\n"
        "  <link name=\"l{0}\"><inertial><origin xyz=\"0.05 0 0\"/><mass value=\"0.2\"/>"
        "<inertia ixx=\"1e-4\" iyy=\"2e-4\" izz=\"2e-4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>"
        "</link>\n",
        i, i - 1, i == 1 ? 0.0 : 0.1, i % 2, (i + 1) % 2);
  return s + "</robot>\n";
}

}  // namespace

TEST_CASE("a URDF chain at the joint limit (kMaxDof) simulates", "[sim][closed-loop][urdf]") {
  // At m = 64 the PID loop has 320 states; an Er-MCSI loop would have 4m + 4m² = 16640, whose
  // dense Newton matrix (2.2 GB) is beyond what a test should allocate.
  const int m = static_cast<int>(limits::kMaxDof);
  auto robot = load_urdf_string(chain_urdf(m), ChainOptions{}, "chain64");
  REQUIRE(robot.ok());
  REQUIRE(robot->dof() == m);
  auto sc = builtin_robot_scenario("hold", *robot);
  REQUIRE(sc.ok());
  sc->duration = 0.05;
  ControllerSpec pid = ControllerSpec::paper(ControllerKind::kPid);
  pid.kp.assign(static_cast<size_t>(m), 50.0);
  pid.ki.assign(static_cast<size_t>(m), 10.0);
  pid.kd.assign(static_cast<size_t>(m), 2.0);
  auto design = synthesize(DesignOptions::paper(m));
  REQUIRE(design.ok());
  auto r = simulate(ClosedLoopSpec{*robot, *design, pid, *sc}, SimulatorOptions{});
  REQUIRE(r.ok());
  CHECK(r->completed());
  REQUIRE(r->metrics.iae.size() == static_cast<size_t>(m));
  for (double v : r->metrics.iae) CHECK(std::isfinite(v));
}

TEST_CASE("closed-loop Jacobian of the PUMA 560 (KDL) matches central differences",
          "[sim][closed-loop][urdf]") {
  auto robot = load_urdf(std::string(ERMCSI_SOURCE_DIR) + "/robots/puma560.urdf", ChainOptions{});
  REQUIRE(robot.ok());
  auto sc = builtin_robot_scenario("point-to-point", *robot);
  REQUIRE(sc.ok());
  sc->torque_limits.assign(6, 1e9);  // no saturation: the torque map is smooth
  auto design = synthesize(DesignOptions::paper(6));
  REQUIRE(design.ok());
  ControllerSpec spec = ControllerSpec::paper(ControllerKind::kType1);
  spec.filters.alpha = 3.0;  // moderate weights, as for the paper arm above
  spec.filters.beta = 5.0;
  ClosedLoopSpec cl{*robot, *design, spec, *sc};
  auto model = ClosedLoopModel::build(cl, SimulatorOptions{});
  REQUIRE(model.ok());
  std::vector<double> y(static_cast<size_t>(model->ny));
  for (size_t i = 0; i < y.size(); ++i) y[i] = 0.05 * std::sin(0.3 + 1.3 * static_cast<double>(i));
  CHECK(jacobian_mismatch(cl, 2.5, y) < 1e-5);
}

TEST_CASE("the closed-loop Jacobian sets every entry, whatever the storage held",
          "[sim][closed-loop]") {
  // CVODE hands jacobian() storage with the previous Jacobian (or garbage) in it; only the
  // entries the Jacobian adds to or never assigns are zeroed, so NaN-filled storage must give
  // exactly the Jacobian written into zeros. Continuous and sampled-data (held u: the ∂ċ/∂x_meas
  // block is zero then) loops, gain and PID controllers.
  for (ControllerKind kind : {ControllerKind::kType2, ControllerKind::kMcs, ControllerKind::kPid})
    for (double rate : {0.0, 1000.0}) {
      INFO(to_string(kind) << ", sample rate " << rate);
      const ClosedLoopSpec spec = paper_spec("paper-normal", 1.0, kind);
      SimulatorOptions opt;
      opt.sample_rate = rate;
      auto model = ClosedLoopModel::build(spec, opt);
      REQUIRE(model.ok());
      ClosedLoopRun run(*model);
      const int n = model->ny;
      std::vector<double> y(static_cast<size_t>(n));
      model->initial_state(y.data());
      for (int k = 0; k < n; ++k) y[static_cast<size_t>(k)] += 0.01 * std::sin(1.0 + k);
      run.begin_segment(0.0, 1e-3, y.data());
      const double nan = std::numeric_limits<double>::quiet_NaN();
      Eigen::MatrixXd stale = Eigen::MatrixXd::Constant(n, n, nan);
      for (int point = 0; point < 2; ++point) {
        for (int k = 0; k < n; ++k) y[static_cast<size_t>(k)] += 1e-3 * std::cos(2.0 + k);
        Eigen::MatrixXd zeroed = Eigen::MatrixXd::Zero(n, n);
        run.jacobian(1e-4, y.data(), Eigen::Map<Eigen::MatrixXd>(zeroed.data(), n, n));
        run.jacobian(1e-4, y.data(), Eigen::Map<Eigen::MatrixXd>(stale.data(), n, n));
        CHECK(stale.allFinite());
        CHECK(stale == zeroed);  // exact: the same bits
      }
    }
}
