#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ermcsi/robot/planar_arm.h"
#include "ermcsi/robot/urdf_robot.h"

using namespace ermcsi;

namespace {

const double kInf = std::numeric_limits<double>::infinity();
const double kPi = 3.14159265358979323846;

std::string repo(const std::string& relative) {
  return std::string(ERMCSI_SOURCE_DIR) + "/" + relative;
}
std::string fixture(const std::string& name) { return repo("tests/robot/urdf/" + name); }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

RobotModel load(const std::string& path, const ChainOptions& options = {}) {
  auto robot = load_urdf(path, options);
  INFO((robot ? std::string() : robot.message()));
  REQUIRE(robot.ok());
  return *robot;
}

RobotModel paper_closed_form(double payload) {
  ArmParameters p = ArmParameters::paper();
  p.payload = payload;
  auto robot = make_planar_robot(p);
  REQUIRE(robot.ok());
  return *robot;
}

// |a − b| <= rel (|b| + floor): relative agreement, with an absolute floor at the quantity's
// typical size so that entries that happen to be near zero (g at q2 = ±90°) do not demand
// agreement far below rounding.
template <typename A, typename B>
bool close(const A& a, const B& b, double rel, double floor) {
  return (a - b).norm() <= rel * (b.norm() + floor);
}

struct State {
  Eigen::VectorXd q, dq, tau;
};

std::vector<State> random_states(int dof, int count, double tau_scale, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi), rate(-3.0, 3.0), unit(-1.0, 1.0);
  std::vector<State> states;
  for (int k = 0; k < count; ++k) {
    State s{Eigen::VectorXd(dof), Eigen::VectorXd(dof), Eigen::VectorXd(dof)};
    for (int i = 0; i < dof; ++i) {
      s.q(i) = angle(rng);
      s.dq(i) = rate(rng);
      s.tau(i) = tau_scale * unit(rng);
    }
    states.push_back(s);
  }
  return states;
}

// Both back ends evaluate exact formulas of the same Lagrangian (closed form vs. KDL's recursive
// algorithms), so they agree to rounding: a few dozen flops of O(1) numbers and a well
// conditioned 2 x 2 M; measured worst 8e-16 relative. 1e-12 leaves three orders of margin.
void check_same_dynamics(const RobotModel& urdf, const RobotModel& closed) {
  REQUIRE(urdf.dof() == closed.dof());
  for (const State& s : random_states(urdf.dof(), 40, 20.0, 20240611u)) {
    CHECK(close(urdf.mass_matrix(s.q), closed.mass_matrix(s.q), 1e-12, 0.01));
    CHECK(close(urdf.gravity(s.q), closed.gravity(s.q), 1e-12, 1.0));
    CHECK(close(urdf.coriolis(s.q, s.dq), closed.coriolis(s.q, s.dq), 1e-12, 1.0));
    CHECK(close(urdf.acceleration(s.q, s.dq, s.tau), closed.acceleration(s.q, s.dq, s.tau), 1e-12,
                1.0));
    // Both potentials are zero with the links horizontal (all centres of mass at height 0).
    CHECK(std::abs(urdf.total_energy(s.q, s.dq) - closed.total_energy(s.q, s.dq)) <=
          1e-12 * (std::abs(closed.total_energy(s.q, s.dq)) + 1.0));
  }
}

// ---- An independent PUMA 560 model from the DH table (not from the URDF) ----------------------

struct DhLink {
  double a, d, alpha, m;
  Eigen::Vector3d r;  // centre of mass in DH frame i
  Eigen::Vector3d I;  // principal moments about the centre of mass, DH frame i axes
};

// Armstrong, Khatib and Burdick (1986) as tabulated in Corke's mdl_puma560.m, with the table's
// own m1 = 0 and I1 = (0, 0.35, 0): the URDF's 1 kg and non-axial moments on link 1 must not
// change anything.
std::vector<DhLink> puma_table() {
  const double h = kPi / 2;
  return {
      {0, 0, h, 0.0, {0, 0, 0}, {0, 0.35, 0}},
      {0.4318, 0, 0, 17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539}},
      {0.0203, 0.15005, -h, 4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125}},
      {0, 0.4318, h, 0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3}},
      {0, 0, -h, 0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3}},
      {0, 0, 0, 0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3}},
  };
}

// Standard DH: T_i = T_{i-1} Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i). frames[i] is DH frame i.
std::vector<Eigen::Isometry3d> dh_frames(const std::vector<DhLink>& table,
                                         const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> frames{Eigen::Isometry3d::Identity()};
  for (size_t i = 0; i < table.size(); ++i) {
    Eigen::Isometry3d A = Eigen::Isometry3d::Identity();
    A.rotate(Eigen::AngleAxisd(q(static_cast<Eigen::Index>(i)), Eigen::Vector3d::UnitZ()));
    A.translate(Eigen::Vector3d(table[i].a, 0, table[i].d));
    A.rotate(Eigen::AngleAxisd(table[i].alpha, Eigen::Vector3d::UnitX()));
    frames.push_back(frames.back() * A);
  }
  return frames;
}

// Point masses of the model: centre of mass of each link (and of the payload) in the base frame.
struct Body {
  double m;
  Eigen::Vector3d p;
  int link;  // 1..6: moved by joints 1..link
};

std::vector<Body> bodies(const std::vector<DhLink>& table, const Eigen::VectorXd& q, double payload,
                         const Eigen::Vector3d& offset) {
  const auto T = dh_frames(table, q);
  std::vector<Body> out;
  for (size_t k = 0; k < table.size(); ++k)
    out.push_back({table[k].m, T[k + 1] * table[k].r, static_cast<int>(k + 1)});
  out.push_back({payload, T.back() * offset, static_cast<int>(table.size())});
  return out;
}

// g_i = ∂V/∂q_i with V = −Σ m gravity·p: g_i = −Σ_{bodies on links k >= i} m gravity·(z_{i-1} ×
// (p − o_{i-1})), the derivative of a point turning about the axis z_{i-1} through o_{i-1}.
Eigen::VectorXd dh_gravity(const Eigen::VectorXd& q, double payload, const Eigen::Vector3d& offset,
                           const Eigen::Vector3d& gravity) {
  const auto table = puma_table();
  const auto T = dh_frames(table, q);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(6);
  for (const Body& b : bodies(table, q, payload, offset))
    for (int i = 1; i <= b.link; ++i) {
      const Eigen::Vector3d z = T[static_cast<size_t>(i - 1)].linear().col(2);
      const Eigen::Vector3d o = T[static_cast<size_t>(i - 1)].translation();
      g(i - 1) -= b.m * gravity.dot(z.cross(b.p - o));
    }
  return g;
}

// M = Σ_k m_k J_vkᵀ J_vk + J_ωkᵀ R_k I_k R_kᵀ J_ωk with geometric Jacobians of each centre of
// mass (joint i moves link k iff i <= k).
Eigen::MatrixXd dh_mass_matrix(const Eigen::VectorXd& q) {
  const auto table = puma_table();
  const auto T = dh_frames(table, q);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
  for (size_t k = 0; k < 6; ++k) {
    Eigen::MatrixXd Jv = Eigen::MatrixXd::Zero(3, 6), Jw = Eigen::MatrixXd::Zero(3, 6);
    const Eigen::Vector3d p = T[k + 1] * table[k].r;
    for (size_t i = 0; i <= k; ++i) {
      const Eigen::Vector3d z = T[i].linear().col(2);
      Jw.col(static_cast<Eigen::Index>(i)) = z;
      Jv.col(static_cast<Eigen::Index>(i)) = z.cross(p - T[i].translation());
    }
    const Eigen::Matrix3d R = T[k + 1].linear();
    const Eigen::Matrix3d I = R * table[k].I.asDiagonal() * R.transpose();
    M += table[k].m * Jv.transpose() * Jv + Jw.transpose() * I * Jw;
  }
  return M;
}

// ---- Energy -----------------------------------------------------------------------------------

struct EnergyRun {
  double max_drift = 0.0;    // max |E(t) − E(0)|, J
  double max_kinetic = 0.0;  // J, the scale of the motion
  double max_rise = -kInf;   // max E(t_{k+1}) − E(t_k), J
};

// The unforced arm (τ = 0) integrated by classical fixed-step RK4 for `duration` at step `h`.
EnergyRun integrate(const RobotModel& robot, double duration, double h) {
  const int n = robot.dof();
  auto dyn = robot.dynamics();
  Eigen::VectorXd q(n), v(n);
  q << 0.3, -0.5, 0.8, 0.2, -0.4, 0.6;
  v << 1.0, -0.5, 0.8, 1.5, -1.0, 2.0;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  const auto f = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) {
    Eigen::VectorXd a(n);
    dyn->acceleration(qq.data(), vv.data(), zero.data(), a.data());
    return a;
  };
  EnergyRun run;
  const double e0 = robot.total_energy(q, v);
  double e_prev = e0;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    const Eigen::VectorXd k1q = v, k1v = f(q, v);
    const Eigen::VectorXd k2q = v + 0.5 * h * k1v, k2v = f(q + 0.5 * h * k1q, k2q);
    const Eigen::VectorXd k3q = v + 0.5 * h * k2v, k3v = f(q + 0.5 * h * k2q, k3q);
    const Eigen::VectorXd k4q = v + h * k3v, k4v = f(q + h * k3q, k4q);
    q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    const double e = robot.total_energy(q, v);
    run.max_drift = std::max(run.max_drift, std::abs(e - e0));
    run.max_kinetic = std::max(run.max_kinetic, 0.5 * v.dot(robot.mass_matrix(q) * v));
    run.max_rise = std::max(run.max_rise, e - e_prev);
    e_prev = e;
  }
  return run;
}

// The PUMA URDF text with <dynamics damping="b_i"/> added to joint i.
std::string puma_with_damping(const std::vector<double>& b) {
  std::string xml = read(repo("robots/puma560.urdf"));
  for (size_t i = 0; i < b.size(); ++i) {
    const size_t joint = xml.find("<joint name=\"joint" + std::to_string(i + 1) + "\"");
    REQUIRE(joint != std::string::npos);
    const size_t axis = xml.find("<axis", joint);
    xml.insert(axis, "<dynamics damping=\"" + std::to_string(b[i]) + "\" friction=\"7\"/>\n    ");
  }
  return xml;
}

// Illustrative viscous damping, N m s/rad. (Corke's motor friction reflected to the joints, B G²
// = 5.8 ... 0.22, would make the wrist stiff, b/J ~ 5000 1/s, without the motor inertia this
// model leaves out: RK4 at h = 0.5 ms would be at its stability limit.)
const std::vector<double> kPumaDamping = {2.0, 3.0, 1.0, 0.02, 0.02, 0.005};

void check_refused(const Expected<RobotModel>& robot, ErrorCode code,
                   const std::vector<std::string>& fragments) {
  REQUIRE_FALSE(robot.ok());
  INFO(robot.message());
  CHECK(robot.error().code == code);
  CHECK(robot.message().find('\n') == std::string::npos);  // one line
  for (const std::string& f : fragments) CHECK(robot.message().find(f) != std::string::npos);
}

}  // namespace

// ---- The paper's arm --------------------------------------------------------------------------

TEST_CASE("paper-two-link.urdf with a 1 kg payload equals the closed form", "[robot][urdf]") {
  ChainOptions options;
  options.payload = 1.0;
  const RobotModel urdf = load(repo("robots/paper-two-link.urdf"), options);
  CHECK(urdf.name() == "paper-two-link");
  CHECK(urdf.source().find("paper-two-link.urdf (base_link → tip), KDL") != std::string::npos);
  CHECK(urdf.payload() == 1.0);
  check_same_dynamics(urdf, paper_closed_form(1.0));
  // The paper's holding torques at θ = 0 (test_planar_arm.cpp): 15.696 and 3.924 N m.
  const Eigen::VectorXd g = urdf.gravity(Eigen::VectorXd::Zero(2));
  CHECK(g(0) == Approx(15.696).epsilon(1e-12));
  CHECK(g(1) == Approx(3.924).epsilon(1e-12));
}

TEST_CASE("paper-two-link.urdf without payload equals the closed form with payload 0",
          "[robot][urdf]") {
  check_same_dynamics(load(repo("robots/paper-two-link.urdf")), paper_closed_form(0.0));
}

TEST_CASE("with_payload replaces the URDF model's payload", "[robot][urdf]") {
  const RobotModel bare = load(repo("robots/paper-two-link.urdf"));
  auto loaded = bare.with_payload(1.0);
  REQUIRE(loaded.ok());
  CHECK(loaded->payload() == 1.0);
  check_same_dynamics(*loaded, paper_closed_form(1.0));
  auto lighter = loaded->with_payload(0.5);  // 0.5 kg in all, not 1.5
  REQUIRE(lighter.ok());
  check_same_dynamics(*lighter, paper_closed_form(0.5));
  check_refused(loaded->with_payload(-1.0), ErrorCode::kInvalidInput,
                {"robot.payload: value -1 is outside the allowed range [0, inf)"});
}

TEST_CASE("with_inertial_scales and with_damping of the URDF arm equal the edited closed form",
          "[robot][urdf]") {
  // Two methods: KDL's chain with each link's mass, centre of mass and inertia about it scaled
  // (through the parallel-axis decomposition of KDL's inertia about the joint), and the closed
  // form of section IV-A with the same ArmParameters edited. Tolerance as above (round-off).
  ChainOptions options;
  options.payload = 1.0;
  const RobotModel urdf = load(repo("robots/paper-two-link.urdf"), options);
  InertialScales s;
  s.mass = {1.0, 1.3};
  s.com = {0.8, 1.25};
  s.inertia = {1.5, 0.7};
  auto scaled = urdf.with_inertial_scales(s);
  REQUIRE(scaled.ok());
  auto damped = scaled->with_damping({0.4, 0.15});
  REQUIRE(damped.ok());
  CHECK(damped->damping() == std::vector<double>{0.4, 0.15});
  ArmParameters p = ArmParameters::paper();
  p.mass = {3.0, 2.0 * 1.3};
  p.com = {0.1 * 0.8, 0.1 * 1.25};
  p.inertia = {0.03 * 1.5, 0.02 * 0.7};
  p.viscous_friction = {0.4, 0.15};
  auto closed = make_planar_robot(p);
  REQUIRE(closed.ok());
  check_same_dynamics(*damped, *closed);
  // The payload is kept by the scaling and replaced on top of it (not scaled).
  auto lighter = damped->with_payload(0.25);
  REQUIRE(lighter.ok());
  p.payload = 0.25;
  check_same_dynamics(*lighter, *make_planar_robot(p));
  // The unscaled robot is untouched (copies share nothing that changed).
  check_same_dynamics(urdf, paper_closed_form(1.0));
  // The planar back end does the same by editing its parameters.
  auto planar = paper_closed_form(1.0).with_inertial_scales(s);
  REQUIRE(planar.ok());
  p.payload = 1.0;
  p.viscous_friction.clear();
  check_same_dynamics(*planar, *make_planar_robot(p));
}

TEST_CASE("bad inertial scales and damping are refused naming the entry", "[robot][urdf]") {
  const RobotModel urdf = load(repo("robots/paper-two-link.urdf"));
  InertialScales s;
  s.mass = {1.0, 0.0};
  check_refused(urdf.with_inertial_scales(s), ErrorCode::kInvalidInput, {"robot.mass_scale[2]"});
  s.mass = {1.0};
  check_refused(urdf.with_inertial_scales(s), ErrorCode::kInvalidInput,
                {"robot.mass_scale", "1 entries", "2 joints"});
  s.mass.clear();
  s.inertia = {1.0, std::nan("")};
  check_refused(urdf.with_inertial_scales(s), ErrorCode::kInvalidInput, {"robot.inertia_scale[2]"});
  check_refused(urdf.with_damping({0.1, -0.1}), ErrorCode::kInvalidInput, {"robot.damping[2]"});
  check_refused(urdf.with_damping({0.1}), ErrorCode::kInvalidInput, {"robot.damping", "2 joints"});
}

TEST_CASE("a payload offset in the tip frame moves the point mass", "[robot][urdf]") {
  // 1 kg 0.05 m beyond the end of link 2 (along it): at θ = 0 joint 2 holds 9.81 (2·0.1 + 1·0.25)
  // and joint 1 holds 9.81 (3·0.1 + 3·0.3 + 2·0.1 + 1·0.25) N m. Exact up to rounding.
  ChainOptions options;
  options.payload = 1.0;
  options.payload_offset = {0.05, 0.0, 0.0};
  const RobotModel urdf = load(repo("robots/paper-two-link.urdf"), options);
  const Eigen::VectorXd g = urdf.gravity(Eigen::VectorXd::Zero(2));
  CHECK(g(1) == Approx(9.81 * (2 * 0.1 + 0.25)).epsilon(1e-12));
  CHECK(g(0) == Approx(9.81 * (3 * 0.1 + 3 * 0.3 + 2 * 0.1 + 1 * 0.25)).epsilon(1e-12));
}

TEST_CASE("limits and names and damping are read from the URDF", "[robot][urdf]") {
  const RobotModel paper = load(repo("robots/paper-two-link.urdf"));
  REQUIRE(paper.dof() == 2);
  CHECK(paper.joints()[0].name == "joint1");
  CHECK(paper.joints()[1].name == "joint2");
  CHECK(paper.effort_limits() == std::vector<double>{30.0, 11.0});
  for (const JointInfo& j : paper.joints()) {  // continuous joints: no position limits
    CHECK(j.lower == -kInf);
    CHECK(j.upper == kInf);
    CHECK(j.damping == 0.0);
  }

  const RobotModel puma = load(repo("robots/puma560.urdf"));
  REQUIRE(puma.dof() == 6);
  CHECK(puma.name() == "puma560");
  CHECK(puma.effort_limits() == std::vector<double>{97.6, 186.4, 89.4, 24.2, 20.1, 21.3});
  const double qlim[6][2] = {{-160, 160}, {-45, 225},  {-225, 45},
                             {-110, 170}, {-100, 100}, {-266, 266}};
  for (size_t i = 0; i < 6; ++i) {
    CHECK(puma.joints()[i].name == "joint" + std::to_string(i + 1));
    CHECK(puma.joints()[i].lower == Approx(qlim[i][0] * kPi / 180).epsilon(1e-15));
    CHECK(puma.joints()[i].upper == Approx(qlim[i][1] * kPi / 180).epsilon(1e-15));
  }
  CHECK(puma.damping() == std::vector<double>(6, 0.0));

  auto damped = load_urdf_string(puma_with_damping(kPumaDamping), {}, "damped.urdf");
  REQUIRE(damped.ok());
  CHECK(damped->damping() == kPumaDamping);  // friction="7" is ignored

  // An effort of 0 (or none) means no limit; a single-link chain via ChainOptions::tip.
  ChainOptions first;
  first.tip = "finger_a";
  const RobotModel fingers = load(fixture("two_leaves.urdf"), first);
  REQUIRE(fingers.dof() == 2);
  CHECK(fingers.effort_limits() == std::vector<double>{10.0, kInf});
  CHECK(fingers.joints()[0].lower == -1.0);
  CHECK(fingers.joints()[0].upper == 1.0);
  ChainOptions second;
  second.tip = "finger_b";
  const RobotModel b = load(fixture("two_leaves.urdf"), second);
  CHECK(b.joints()[1].name == "joint_b");
  CHECK(b.joints()[1].effort_limit == 5.0);
  CHECK(b.joints()[1].lower == -kInf);  // continuous: the <limit lower/upper> are not used
  CHECK(b.joints()[1].upper == kInf);
}

// ---- The PUMA 560 against the DH table ----------------------------------------------------------

TEST_CASE("puma560.urdf: gravity torques match Corke's gravload at the zero pose",
          "[robot][urdf]") {
  const RobotModel puma = load(repo("robots/puma560.urdf"));
  const Eigen::VectorXd g = puma.gravity(Eigen::VectorXd::Zero(6));
  // RTB: p560.gravload(qz) = [0 37.4837 0.2489 0 0 0] N m, printed to 4 decimals.
  CHECK(std::abs(g(0)) < 1e-12);
  CHECK(g(1) == Approx(37.4837).margin(5e-5));
  CHECK(g(2) == Approx(0.2489).margin(5e-5));
  CHECK(g.tail(3).norm() < 1e-12);
}

TEST_CASE("puma560.urdf: gravity and M(q) match an independent DH computation", "[robot][urdf]") {
  const Eigen::Vector3d gravity(0, 0, -9.81), offset(0.01, 0.02, 0.1);
  ChainOptions options;
  options.payload = 1.5;
  options.payload_offset = offset;
  const RobotModel bare = load(repo("robots/puma560.urdf"));
  const RobotModel loaded = load(repo("robots/puma560.urdf"), options);
  std::vector<State> states = random_states(6, 20, 0.0, 7u);
  states.push_back({Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(6)});
  for (const State& s : states) {
    // Two different algorithms (KDL's recursions vs. explicit Jacobians) on ~1 m, ~20 kg
    // numbers agree to rounding, measured worst 3e-16 relative; 1e-12 with a floor of 1 N m
    // (1 kg m²) leaves three orders of margin but catches any wrong frame, sign or offset.
    CHECK(close(bare.gravity(s.q), dh_gravity(s.q, 0.0, offset, gravity), 1e-12, 1.0));
    CHECK(close(loaded.gravity(s.q), dh_gravity(s.q, 1.5, offset, gravity), 1e-12, 1.0));
    CHECK(close(bare.mass_matrix(s.q), dh_mass_matrix(s.q), 1e-12, 1.0));
  }
}

TEST_CASE("puma560.urdf: gravity follows ChainOptions::gravity", "[robot][urdf]") {
  ChainOptions sideways;
  sideways.gravity = {9.81, 0.0, 0.0};  // the arm mounted on a wall
  const RobotModel puma = load(repo("robots/puma560.urdf"), sideways);
  for (const State& s : random_states(6, 5, 0.0, 11u))
    CHECK(close(puma.gravity(s.q), dh_gravity(s.q, 0.0, Eigen::Vector3d::Zero(), sideways.gravity),
                1e-12, 1.0));
}

// ---- Energy and damping -------------------------------------------------------------------------

TEST_CASE("the passive PUMA conserves energy under RK4 at 4th order", "[robot][urdf]") {
  const RobotModel puma = load(repo("robots/puma560.urdf"));
  const EnergyRun coarse = integrate(puma, 1.0, 1e-3), fine = integrate(puma, 1.0, 5e-4);
  INFO("drift " << coarse.max_drift << " J then " << fine.max_drift << " J, max kinetic "
                << coarse.max_kinetic << " J");
  // RK4's global error is O(h⁴): halving h divides the drift by 16. Measured: drift 3e-10 of
  // the largest kinetic energy (26.6 J) at h = 1 ms and a ratio of 15.9; the bounds allow 30x on
  // the drift and higher-order terms in the ratio (order 3.6 .. 4.4), while a wrong M, C or g
  // (energy not conserved at all) or a first-order error would fail them.
  CHECK(coarse.max_drift / coarse.max_kinetic < 1e-8);
  CHECK(coarse.max_drift / fine.max_drift > 12.0);
  CHECK(coarse.max_drift / fine.max_drift < 21.0);
}

TEST_CASE("the damped PUMA loses energy at every step", "[robot][urdf]") {
  auto puma = load_urdf_string(puma_with_damping(kPumaDamping), {}, "damped.urdf");
  REQUIRE(puma.ok());
  const EnergyRun run = integrate(*puma, 1.0, 5e-4);
  INFO("largest rise between steps " << run.max_rise << " J");
  // dE/dt = −q̇ᵀ D q̇ < 0. RK4's energy error per step (~3e-13 J, from the passive drift
  // above) is far below the smallest loss per step (measured >= 7e-4 J), so any rise means the
  // damping is applied with the wrong sign or not at all.
  CHECK(run.max_rise < 0.0);
}

TEST_CASE("damping enters as -M^-1 D qdot", "[robot][urdf]") {
  const RobotModel plain = load(repo("robots/puma560.urdf"));
  auto damped = load_urdf_string(puma_with_damping(kPumaDamping), {}, "damped.urdf");
  REQUIRE(damped.ok());
  const Eigen::VectorXd D = Eigen::Map<const Eigen::VectorXd>(kPumaDamping.data(), 6);
  for (const State& s : random_states(6, 20, 50.0, 3u)) {
    const Eigen::VectorXd diff =
        damped->acceleration(s.q, s.dq, s.tau) - plain.acceleration(s.q, s.dq, s.tau);
    const Eigen::VectorXd expected = -plain.mass_matrix(s.q).llt().solve(D.cwiseProduct(s.dq));
    // Two solves with M (ill-conditioned by the light wrist) subtracted: measured worst 4e-12
    // relative; 1e-9 leaves margin and still catches a wrong sign, factor or missing joint.
    CHECK(close(diff, expected, 1e-9, 1.0));
    // The bias and M themselves do not include damping.
    CHECK(close(damped->coriolis(s.q, s.dq), plain.coriolis(s.q, s.dq), 1e-15, 1.0));
  }
}

// ---- Refusals -----------------------------------------------------------------------------------

TEST_CASE("URDF refusals: malformed XML gives the line", "[robot][urdf]") {
  const std::string path = fixture("malformed.urdf");
  const int line = line_of(read(path), "</lnk>");
  check_refused(load_urdf(path, {}), ErrorCode::kInvalidInput,
                {path + ":" + std::to_string(line) + ": malformed XML"});
  check_refused(load_urdf_string("", {}, "empty.urdf"), ErrorCode::kInvalidInput,
                {"empty.urdf:1: malformed XML"});
}

TEST_CASE("URDF refusals: bytes that are not UTF-8 give the line", "[robot][urdf]") {
  // A Latin-1 byte in the robot's name would otherwise reach the JSON reports (which must be
  // UTF-8) and fail them at the end of a run; overlong forms and surrogates are refused too.
  const std::string xml = read(repo("robots/paper-two-link.urdf"));
  const std::string tag = "<robot name=\"";
  const std::size_t at = xml.find(tag);
  REQUIRE(at != std::string::npos);
  const std::string line = std::to_string(line_of(xml, tag));
  const auto named = [&](const std::string& bytes) {
    std::string edited = xml;
    edited.insert(at + tag.size(), bytes);
    return edited;
  };
  for (const auto& [bytes, shown] : std::vector<std::pair<std::string, std::string>>{
           {"bad\xff", "0xff"},           // never in UTF-8
           {"caf\xe9", "0xe9"},           // Latin-1 é: a lead byte without continuation
           {"\xc0\xaf", "0xc0"},          // overlong '/'
           {"\xed\xa0\x80", "0xed"},      // the surrogate U+D800
           {"\xf4\x90\x80\x80", "0xf4"}}) {  // above U+10FFFF
    INFO(shown);
    check_refused(load_urdf_string(named(bytes), {}, "latin1.urdf"), ErrorCode::kInvalidInput,
                  {"latin1.urdf:" + line + ": not valid UTF-8 (byte " + shown + ")"});
  }
  // Valid multi-byte UTF-8 (é, ‖, an emoji) is a name like any other.
  auto ok = load_urdf_string(named("caf\xc3\xa9-\xe2\x80\x96-\xf0\x9f\xa4\x96-"), {}, "utf8.urdf");
  REQUIRE(ok.ok());
  CHECK(ok->name().rfind("caf\xc3\xa9-", 0) == 0);
}

TEST_CASE("URDF refusals: missing file", "[robot][urdf]") {
  check_refused(load_urdf(repo("robots/no-such-robot.urdf"), {}), ErrorCode::kIoError,
                {"no-such-robot.urdf"});
}

TEST_CASE("URDF refusals: bad options", "[robot][urdf]") {
  const std::string path = repo("robots/paper-two-link.urdf");
  ChainOptions heavy;
  heavy.payload = -1.0;
  check_refused(load_urdf(path, heavy), ErrorCode::kInvalidInput,
                {"robot.payload: value -1 is outside the allowed range [0, inf)"});
  ChainOptions nan_gravity;
  nan_gravity.gravity.z() = std::nan("");
  check_refused(load_urdf(path, nan_gravity), ErrorCode::kInvalidInput, {"robot.gravity[3]"});
}

TEST_CASE("URDF refusals: unknown base or tip and tip not below base", "[robot][urdf]") {
  const std::string path = repo("robots/paper-two-link.urdf");
  ChainOptions base;
  base.base = "pedestal";
  check_refused(load_urdf(path, base), ErrorCode::kInvalidInput,
                {"unknown base link 'pedestal'", "base_link", "link1", "tip"});
  ChainOptions tip;
  tip.tip = "gripper";
  check_refused(load_urdf(path, tip), ErrorCode::kInvalidInput, {"unknown tip link 'gripper'"});
  ChainOptions upside_down;
  upside_down.base = "link2";
  upside_down.tip = "link1";
  check_refused(load_urdf(path, upside_down), ErrorCode::kInvalidInput,
                {"tip link 'link1' is not below base link 'link2'"});
  ChainOptions static_only;
  static_only.base = "link2";  // link2 -> tip is one fixed joint
  check_refused(load_urdf(path, static_only), ErrorCode::kInvalidInput,
                {"no revolute or continuous joint"});
}

TEST_CASE("URDF refusals: several leaves and no tip names the leaves", "[robot][urdf]") {
  check_refused(load_urdf(fixture("two_leaves.urdf"), {}), ErrorCode::kInvalidInput,
                {"2 leaves", "finger_a", "finger_b", "robot.tip"});
}

TEST_CASE("URDF refusals: links without a usable inertia", "[robot][urdf]") {
  struct Case {
    const char* file;
    const char* says;
  };
  for (const Case& c : {Case{"no_inertial.urdf", "has no <inertial>"},
                        Case{"zero_mass.urdf", "<mass value=\"0\"> must be > 0"},
                        Case{"negative_mass.urdf", "<mass value=\"-2\"> must be > 0"},
                        Case{"non_pd_inertia.urdf", "not positive definite"}}) {
    const std::string path = fixture(c.file);
    const int line = line_of(read(path), "<link name=\"link2\"");
    check_refused(load_urdf(path, {}), ErrorCode::kInvalidInput,
                  {path + ":" + std::to_string(line) + ": link 'link2'", c.says});
  }
}

TEST_CASE("URDF refusals: prismatic and mimic joints", "[robot][urdf]") {
  for (const auto& c : {std::make_pair("prismatic.urdf", "prismatic joints are not supported"),
                        std::make_pair("mimic.urdf", "mimic joints are not supported")}) {
    const std::string path = fixture(c.first);
    const int line = line_of(read(path), "<joint name=\"joint2\"");
    check_refused(load_urdf(path, {}), ErrorCode::kInvalidInput,
                  {path + ":" + std::to_string(line) + ": joint 'joint2'", c.second});
  }
}

TEST_CASE("URDF refusals: what urdfdom refuses is reported with its reason", "[robot][urdf]") {
  std::string xml = read(repo("robots/paper-two-link.urdf"));
  xml.replace(xml.find("<mass value=\"3\"/>"), 17, "<mass value=\"three\"/>");
  check_refused(load_urdf_string(xml, {}, "words.urdf"), ErrorCode::kInvalidInput,
                {"words.urdf: not a valid URDF", "three", "link1"});
}
