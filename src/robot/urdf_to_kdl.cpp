#include "robot/urdf_to_kdl.h"

#include <console_bridge/console.h>
#include <fmt/format.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <utility>

#include "ermcsi/core/checks.h"
#include "ermcsi/core/limits.h"

namespace ermcsi {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr size_t kNamesShown = 8;  // names listed in "unknown link" / "several leaves" messages

// ---- Messages ------------------------------------------------------------------------------

// The line of every top-level <link name=...> and <joint name=...> element, so that a message
// about a link or joint points at it: urdfdom's model keeps no line numbers.
class Lines {
 public:
  explicit Lines(const TiXmlDocument& doc) {
    const TiXmlElement* robot = doc.RootElement();
    if (!robot) return;
    for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const char* name = e->Attribute("name");
      if (!name) continue;
      if (e->ValueStr() == "link") links_.emplace(name, e->Row());
      if (e->ValueStr() == "joint") joints_.emplace(name, e->Row());
    }
  }
  int link(const std::string& name) const { return find(links_, name); }
  int joint(const std::string& name) const { return find(joints_, name); }

 private:
  static int find(const std::map<std::string, int>& m, const std::string& name) {
    const auto it = m.find(name);
    return it == m.end() ? 0 : it->second;
  }
  std::map<std::string, int> links_, joints_;
};

// Builds the one-line kInvalidInput messages "source:LINE: link 'x': what".
class Where {
 public:
  Where(const std::string& source, const Lines& lines) : source_(source), lines_(lines) {}
  Error link(const std::string& name, const std::string& what) const {
    return invalid_input(fmt::format("{}: link '{}': {}", at(lines_.link(name)), name, what));
  }
  Error joint(const std::string& name, const std::string& what) const {
    return invalid_input(fmt::format("{}: joint '{}': {}", at(lines_.joint(name)), name, what));
  }
  Error file(const std::string& what) const {
    return invalid_input(fmt::format("{}: {}", source_, what));
  }
  const std::string& source() const { return source_; }

 private:
  std::string at(int line) const {
    return line > 0 ? fmt::format("{}:{}", source_, line) : source_;
  }
  const std::string& source_;
  const Lines& lines_;
};

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size() && i < kNamesShown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > kNamesShown) s += fmt::format(", ... ({} in all)", names.size());
  return s;
}

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

// ---- Parsing -------------------------------------------------------------------------------

// Offset of the first byte of `text` that is not part of a valid UTF-8 sequence (overlong forms,
// surrogates and code points above U+10FFFF included), or npos. Hand-written: TinyXML does not
// check the encoding, and none of the dependencies offers a validator short of linking ICU.
std::size_t invalid_utf8_at(const std::string& text) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = byte(i);
    const std::size_t n = c < 0x80           ? 1
                          : (c >> 5) == 0x06 ? 2
                          : (c >> 4) == 0x0e ? 3
                          : (c >> 3) == 0x1e ? 4
                                             : 0;  // a continuation byte or 0xf8-0xff
    if (n == 0 || i + n > text.size()) return i;
    unsigned long cp = n == 1 ? c : c & (0x7f >> n);
    for (std::size_t k = 1; k < n; ++k) {
      if ((byte(i + k) & 0xc0) != 0x80) return i;
      cp = (cp << 6) | (byte(i + k) & 0x3f);
    }
    static constexpr unsigned long kMin[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kMin[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return i;
    i += n;
  }
  return std::string::npos;
}

// urdfdom does not report line numbers, so well-formedness is checked first with TinyXML, the
// parser urdfdom itself uses (Debian's urdfdom 3.0 is built on TinyXML 2.6, libtinyxml-dev): a
// document TinyXML accepts here is exactly one urdfdom can read.
Status check_well_formed(const std::string& xml, const std::string& source, TiXmlDocument& doc) {
  // The document is parsed as UTF-8, and the robot's, links' and joints' names end up in JSON
  // reports, which must be valid UTF-8: a stray Latin-1 byte is refused here with its line
  // rather than failing the report at the end of a run.
  if (const std::size_t at = invalid_utf8_at(xml); at != std::string::npos) {
    const auto end = xml.begin() + static_cast<std::ptrdiff_t>(at);
    const auto line = 1 + std::count(xml.begin(), end, '\n');
    return invalid_input(fmt::format("{}:{}: not valid UTF-8 (byte 0x{:02x}); the file must be "
                                     "UTF-8 encoded", source, line,
                                     static_cast<unsigned char>(xml[at])));
  }
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (!doc.Error()) return Status::Ok();
  return invalid_input(fmt::format("{}:{}: malformed XML: {}", source, std::max(1, doc.ErrorRow()),
                                   doc.ErrorDesc()));
}

// urdfdom says why it refused a file only through console_bridge's process-global log, and for
// some errors (a <mass value="abc">) it logs the error, drops the element and still returns a
// model. So while parsing, the log goes to this handler (and not to stderr), and any error it
// records refuses the file. It is a static object, not a local, because console_bridge keeps a
// pointer to the previous handler after the swap back.
class LogCapture final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*file*/,
           int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    // The first error is the specific one ("mass [abc] is not a float"); the second names the
    // element it was in ("Could not parse inertial element for Link [b]"); later ones repeat.
    if (errors_.size() < 2) errors_.push_back(one_line(text));
    ++count_;
  }
  void clear() {
    errors_.clear();
    count_ = 0;
  }
  bool any() const { return count_ > 0; }
  std::string reason() const {
    if (errors_.empty()) return "urdfdom gave no reason";
    return errors_.size() == 1 ? errors_[0] : errors_[0] + "; " + errors_[1];
  }

 private:
  std::vector<std::string> errors_;
  int count_ = 0;
};

Expected<urdf::ModelInterfaceSharedPtr> parse_urdf(const std::string& xml,
                                                   const std::string& source) {
  static std::mutex mutex;  // guards console_bridge's global handler and level, and `capture`
  static LogCapture capture;
  const std::lock_guard<std::mutex> lock(mutex);
  capture.clear();
  const console_bridge::LogLevel level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);  // errors must reach us
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string thrown;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    thrown = one_line(e.what());
  } catch (...) {
    thrown = "unknown exception in urdfdom";
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(level);
  if (model && thrown.empty() && !capture.any()) return model;
  return invalid_input(
      fmt::format("{}: not a valid URDF: {}", source, thrown.empty() ? capture.reason() : thrown));
}

// ---- The chain base -> tip -----------------------------------------------------------------

std::vector<std::string> link_names(const urdf::ModelInterface& model) {
  std::vector<std::string> names;
  for (const auto& entry : model.links_) names.push_back(entry.first);
  return names;
}

std::vector<std::string> leaves_below(const urdf::Link& base) {
  std::vector<std::string> leaves;
  std::vector<const urdf::Link*> stack{&base};
  while (!stack.empty()) {
    const urdf::Link* link = stack.back();
    stack.pop_back();
    if (link->child_links.empty() && link != &base) leaves.push_back(link->name);
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.push_back(it->get());
  }
  return leaves;
}

Expected<urdf::LinkConstSharedPtr> find_link(const urdf::ModelInterface& model,
                                             const std::string& name, const char* role,
                                             const Where& where) {
  urdf::LinkConstSharedPtr link = model.getLink(name);
  if (link) return link;
  return where.file(fmt::format("unknown {} link '{}' (robot.{}); the links are: {}", role, name,
                                role, join_names(link_names(model))));
}

Expected<urdf::LinkConstSharedPtr> find_tip(const urdf::ModelInterface& model,
                                            const urdf::Link& base, const std::string& tip,
                                            const Where& where) {
  if (!tip.empty()) return find_link(model, tip, "tip", where);
  const std::vector<std::string> leaves = leaves_below(base);
  if (leaves.empty())
    return where.link(base.name, "the base link has no child links, so there is no chain");
  if (leaves.size() > 1)
    return where.file(
        fmt::format("the tree below link '{}' has {} leaves ({}): choose the "
                    "chain's last link with robot.tip",
                    base.name, leaves.size(), join_names(leaves)));
  return model.getLink(leaves[0]);
}

// The links base, ..., tip.
Expected<std::vector<urdf::LinkConstSharedPtr>> chain_links(const urdf::ModelInterface& model,
                                                            const std::string& base_name,
                                                            const std::string& tip_name,
                                                            const Where& where) {
  const std::string root = base_name.empty() ? model.getRoot()->name : base_name;
  auto base = find_link(model, root, "base", where);
  if (!base) return base.error();
  auto tip = find_tip(model, **base, tip_name, where);
  if (!tip) return tip.error();
  if (*tip == *base)
    return where.link((*tip)->name, "is both the base and the tip: the chain has no joints");
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = *tip; l != *base; l = l->getParent()) {
    if (!l)
      return where.file(
          fmt::format("tip link '{}' is not below base link '{}'", (*tip)->name, (*base)->name));
    path.push_back(l);
  }
  path.push_back(*base);
  std::reverse(path.begin(), path.end());
  return path;
}

// ---- Joints --------------------------------------------------------------------------------

bool actuated(const urdf::Joint& j) {
  return j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS;
}

const char* type_name(const urdf::Joint& j) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown-type";
  }
}

Status check_joint_type(const urdf::Joint& j, const Where& where) {
  if (j.mimic)
    return where.joint(j.name, fmt::format("mimic joints are not supported (it mimics '{}')",
                                           j.mimic->joint_name));
  if (actuated(j) || j.type == urdf::Joint::FIXED) return Status::Ok();
  return where.joint(j.name, fmt::format("{} joints are not supported (only revolute, continuous "
                                         "and fixed joints)",
                                         type_name(j)));
}

bool finite(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) &&
         std::isfinite(p.position.z) && std::isfinite(p.rotation.x) &&
         std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) && std::isfinite(p.rotation.w);
}

KDL::Frame to_kdl(const urdf::Pose& p) {
  urdf::Rotation r = p.rotation;
  r.normalize();  // KDL::Rotation::Quaternion assumes a unit quaternion
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

Status check_effort(const urdf::Joint& j, const Where& where) {
  const double e = j.limits->effort;
  if (std::isfinite(e) && e >= 0.0) return Status::Ok();
  return where.joint(j.name, fmt::format("<limit effort> {} N m must be >= 0 (0 or absent = no "
                                         "limit)",
                                         format_number(e)));
}

Expected<JointInfo> joint_info(const urdf::Joint& j, const Where& where) {
  JointInfo info;
  info.name = j.name;
  if (j.limits) {
    ERMCSI_RETURN_IF_ERROR(check_effort(j, where));
    // urdfdom reads a missing effort attribute as 0; a zero torque limit would make the joint
    // useless, so both mean "no limit".
    if (j.limits->effort > 0.0) info.effort_limit = j.limits->effort;
    if (j.type == urdf::Joint::REVOLUTE) {
      const double lo = j.limits->lower, hi = j.limits->upper;
      if (!std::isfinite(lo) || !std::isfinite(hi) || lo > hi)
        return where.joint(j.name, fmt::format("<limit lower=\"{}\" upper=\"{}\"> must be finite "
                                               "with lower <= upper, rad",
                                               format_number(lo), format_number(hi)));
      info.lower = lo;
      info.upper = hi;
    }
  }
  if (j.type == urdf::Joint::CONTINUOUS) info.lower = -kInf, info.upper = kInf;
  if (j.dynamics) {
    const double b = j.dynamics->damping;
    if (!std::isfinite(b) || b < 0.0)
      return where.joint(
          j.name, fmt::format("<dynamics damping> {} N m s/rad must be >= 0", format_number(b)));
    info.damping = b;
  }
  return info;
}

Expected<KDL::Joint> kdl_joint(const urdf::Joint& j, const KDL::Frame& origin, const Where& where) {
  if (!actuated(j)) return KDL::Joint(j.name, KDL::Joint::Fixed);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  const double norm = axis.Norm();
  if (!std::isfinite(norm) || norm == 0.0)
    return where.joint(j.name, fmt::format("<axis xyz=\"{} {} {}\"> must be a finite nonzero "
                                           "vector",
                                           format_number(j.axis.x), format_number(j.axis.y),
                                           format_number(j.axis.z)));
  // The axis is given in the joint frame; KDL wants it in the parent link's frame. The damping
  // stays out of KDL::Joint: KDL's solvers ignore it and the back end applies D q̇ itself.
  return KDL::Joint(j.name, origin.p, origin.M * (axis / norm), KDL::Joint::RotAxis);
}

// ---- Links ---------------------------------------------------------------------------------

// How a link's <inertial> matters: kBase = fixed to the world (before the first actuated joint,
// ignored); kMoving = the child of an actuated joint (needs mass > 0 and a positive definite
// inertia, so that M(q) is positive definite); kCarried = bolted by a fixed joint to a moving link
// (may be massless).
enum class Role { kBase, kMoving, kCarried };

Status check_inertial_values(const urdf::Link& link, Role role, const Where& where) {
  const urdf::Inertial& in = *link.inertial;
  for (double v : {in.mass, in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz})
    if (!std::isfinite(v)) return where.link(link.name, "<inertial> has a non-finite value");
  if (!finite(in.origin)) return where.link(link.name, "<inertial><origin> is not finite");
  const bool mass_ok = role == Role::kMoving ? in.mass > 0.0 : in.mass >= 0.0;
  if (!mass_ok)
    return where.link(link.name,
                      fmt::format("<mass value=\"{}\"> must be {} 0 kg", format_number(in.mass),
                                  role == Role::kMoving ? ">" : ">="));
  return Status::Ok();
}

Eigen::Matrix3d inertia_matrix(const urdf::Inertial& in) {
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return I;
}

Status check_definite(const urdf::Link& link, Role role, const Where& where) {
  const Eigen::Matrix3d I = inertia_matrix(*link.inertial);
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  // Semi-definite allows the rounding of the eigen solver (a few ulps of the largest moment).
  const double slack = 16 * std::numeric_limits<double>::epsilon() * moments.cwiseAbs().maxCoeff();
  const bool ok = role == Role::kMoving ? moments(0) > 0.0 : moments(0) >= -slack;
  if (ok) return Status::Ok();
  return where.link(
      link.name,
      fmt::format("<inertia> is not positive {}definite: principal moments {:.6g}, "
                  "{:.6g}, {:.6g} kg m²",
                  role == Role::kMoving ? "" : "semi-", moments(0), moments(1), moments(2)));
}

Expected<KDL::RigidBodyInertia> link_inertia(const urdf::Link& link, Role role,
                                             const Where& where) {
  if (role == Role::kBase) return KDL::RigidBodyInertia::Zero();
  if (!link.inertial) {
    if (role == Role::kCarried) return KDL::RigidBodyInertia::Zero();
    return where.link(link.name,
                      "has no <inertial>: a link moved by a revolute or continuous "
                      "joint needs a mass > 0 and a positive definite inertia");
  }
  ERMCSI_RETURN_IF_ERROR(check_inertial_values(link, role, where));
  ERMCSI_RETURN_IF_ERROR(check_definite(link, role, where));
  // URDF gives the inertia about the centre of mass in the <inertial><origin> frame; KDL wants
  // the centre of mass and the rotational inertia about it in the link frame: I = R I' Rᵀ.
  const KDL::Frame com = to_kdl(link.inertial->origin);
  const Eigen::Matrix3d R =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(com.M.data);
  const Eigen::Matrix3d I = R * inertia_matrix(*link.inertial) * R.transpose();
  return KDL::RigidBodyInertia(
      link.inertial->mass, com.p,
      KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

// ---- Assembly ------------------------------------------------------------------------------

// Appends the segment of `link` (its parent joint + its inertia) to `out`.
Status add_segment(const urdf::Link& link, bool& moving, UrdfChain& out, const Where& where) {
  const urdf::Joint& joint = *link.parent_joint;
  ERMCSI_RETURN_IF_ERROR(check_joint_type(joint, where));
  if (!finite(joint.parent_to_joint_origin_transform))
    return where.joint(joint.name, "<origin> is not finite");
  const KDL::Frame origin = to_kdl(joint.parent_to_joint_origin_transform);
  auto kj = kdl_joint(joint, origin, where);
  if (!kj) return kj.error();
  if (actuated(joint)) {
    moving = true;
    auto info = joint_info(joint, where);
    if (!info) return info.error();
    out.joints.push_back(std::move(*info));
  }
  const Role role = !moving ? Role::kBase : actuated(joint) ? Role::kMoving : Role::kCarried;
  auto inertia = link_inertia(link, role, where);
  if (!inertia) return inertia.error();
  out.chain.addSegment(KDL::Segment(link.name, *kj, origin, *inertia));
  return Status::Ok();
}

Expected<UrdfChain> build_chain(const urdf::ModelInterface& model,
                                const std::vector<urdf::LinkConstSharedPtr>& path,
                                const Where& where) {
  UrdfChain out;
  out.robot_name = model.getName();
  out.base = path.front()->name;
  out.tip = path.back()->name;
  bool moving = false;  // after the first actuated joint
  for (size_t i = 1; i < path.size(); ++i)
    ERMCSI_RETURN_IF_ERROR(add_segment(*path[i], moving, out, where));
  if (out.joints.empty())
    return where.file(fmt::format("the chain '{}' -> '{}' has no revolute or continuous joint",
                                  out.base, out.tip));
  ERMCSI_RETURN_IF_ERROR(limits::require_int_within_limit(where.source() + ": actuated joints",
                                                          static_cast<long long>(out.joints.size()),
                                                          1, limits::kMaxDof, "kMaxDof"));
  return out;
}

}  // namespace

Expected<UrdfChain> urdf_to_kdl_chain(const std::string& xml, const std::string& base,
                                      const std::string& tip, const std::string& source) {
  TiXmlDocument doc;
  ERMCSI_RETURN_IF_ERROR(check_well_formed(xml, source, doc));
  auto model = parse_urdf(xml, source);
  if (!model) return model.error();
  const Lines lines(doc);
  const Where where(source, lines);
  try {  // KDL and the standard library may throw (bad_alloc, KDL's joint_type_ex)
    auto path = chain_links(**model, base, tip, where);
    if (!path) return path.error();
    return build_chain(**model, *path, where);
  } catch (const std::exception& e) {
    return where.file(fmt::format("cannot build the KDL chain: {}", one_line(e.what())));
  } catch (...) {
    return where.file("cannot build the KDL chain: unknown exception");
  }
}

}  // namespace ermcsi
