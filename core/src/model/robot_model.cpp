// RobotModel: urdfdom parses the file, our own converter (below) turns the base -> tip path of the URDF
// tree into one KDL chain, and preallocated KDL solvers answer every query without touching the heap.
// kdl_parser is deliberately not used: it drags in ROS 1 (see ../shared/design/build-notes.md).
#include "model/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <limits>
#include <mutex>
#include <sstream>

#include "haptel/sdk/input_bounds.hpp"

namespace haptel::model {
namespace {

// urdfdom reports why a parse failed only through console_bridge. While one is alive, this handler
// collects those messages (instead of printing them) so they can go into the ModelError.
class ConsoleCapture : public console_bridge::OutputHandler {
 public:
  ConsoleCapture() : lock_(mutex()) { console_bridge::useOutputHandler(this); }
  ~ConsoleCapture() override { console_bridge::restorePreviousOutputHandler(); }
  ConsoleCapture(const ConsoleCapture&) = delete;
  ConsoleCapture& operator=(const ConsoleCapture&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_WARN) return;
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ = true;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }
  // urdfdom logs some errors (e.g. a malformed <inertial>) and still returns a model.
  bool had_errors() const { return errors_; }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::string text_;
  bool errors_ = false;
};

// Line numbers for messages: urdfdom does not keep them, so the same text is also read with TinyXML and
// elements are looked up by tag and name.
class XmlLines {
 public:
  explicit XmlLines(const std::string& xml) { doc_.Parse(xml.c_str()); }
  bool syntax_error() const { return doc_.Error(); }
  std::string syntax_message() const {
    std::ostringstream s;
    s << "line " << doc_.ErrorRow() << ", column " << doc_.ErrorCol() << ": XML syntax error: " << doc_.ErrorDesc();
    return s.str();
  }
  // Line of <tag name="name"> directly under <robot>, or 0 if not found.
  int line_of(const char* tag, const std::string& name) const {
    const TiXmlElement* robot = doc_.FirstChildElement("robot");
    if (robot == nullptr) return 0;
    for (const TiXmlElement* e = robot->FirstChildElement(tag); e != nullptr; e = e->NextSiblingElement(tag)) {
      const char* n = e->Attribute("name");
      if (n != nullptr && name == n) return e->Row();
    }
    return 0;
  }
  // "line N: " prefix for the first [name] mentioned in urdfdom's message that names a link or joint.
  std::string locate(const std::string& message) const {
    for (std::size_t open = message.find('['); open != std::string::npos; open = message.find('[', open + 1)) {
      const std::size_t close = message.find(']', open);
      if (close == std::string::npos) break;
      const std::string name = message.substr(open + 1, close - open - 1);
      for (const char* tag : {"joint", "link"}) {
        if (const int line = line_of(tag, name); line > 0) {
          return "line " + std::to_string(line) + " (" + tag + " '" + name + "'): ";
        }
      }
    }
    return {};
  }

 private:
  TiXmlDocument doc_;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw ModelError("URDF '" + path + "': " + what);
}

KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

Eigen::Isometry3d to_eigen(const KDL::Frame& f) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
    T.translation()(r) = f.p(r);
  }
  return T;
}

// A link's inertial in its own frame: mass, CoG and the rotational inertia about the CoG. URDF gives
// the inertia tensor in the inertial origin's frame, so a rotated origin turns it: I_L = R I R^T.
struct LinkInertial {
  double mass = 0;
  Eigen::Vector3d cog = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_cog = Eigen::Matrix3d::Zero();
};

LinkInertial inertial_of(const urdf::Link& link) {
  LinkInertial out;
  if (!link.inertial) return out;
  const urdf::Inertial& in = *link.inertial;
  out.mass = in.mass;
  out.cog = Eigen::Vector3d(in.origin.position.x, in.origin.position.y, in.origin.position.z);
  const Eigen::Quaterniond rot(in.origin.rotation.w, in.origin.rotation.x, in.origin.rotation.y, in.origin.rotation.z);
  Eigen::Matrix3d I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Matrix3d R = rot.normalized().toRotationMatrix();
  out.I_cog = R * I * R.transpose();
  return out;
}

KDL::RigidBodyInertia to_kdl(const LinkInertial& in) {
  const Eigen::Matrix3d& I = in.I_cog;
  // KDL's RigidBodyInertia takes the rotational inertia about the CoG and shifts it to the link origin.
  return KDL::RigidBodyInertia(in.mass, KDL::Vector(in.cog.x(), in.cog.y(), in.cog.z()),
                               KDL::RotationalInertia(I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)));
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FIXED:
      return "fixed";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

// The URDF's text, within the size and nesting the XML parser can take.
std::string read_file(const std::string& path) {
  try {
    std::string xml = sdk::read_text_file(path);
    sdk::check_xml_nesting(xml, path);
    return xml;
  } catch (const sdk::InputBoundsError& e) {
    throw ModelError(std::string("URDF ") + e.what());
  }
}

// Why a link's inertial is not a body's, "" when it is one: finite; on a link a joint moves, a declared
// <inertial> has a mass > 0 (a massless link leaves the element out); a rotational inertia whose
// principal moments are >= 0. (The triangle inequality between them is not asked: hand-written URDFs,
// this project's test models among them, often break it, and the dynamics stay well defined.)
std::string inertial_problem(const urdf::Link& link, const LinkInertial& in, bool moved) {
  if (!std::isfinite(in.mass) || in.mass < 0 || !in.I_cog.allFinite() || !in.cog.allFinite())
    return "<inertial> needs a finite mass >= 0 and finite inertia and origin";
  if (moved && link.inertial && !(in.mass > 0))
    return "<inertial> has mass 0 on a link a joint moves (give its mass, or leave <inertial> out for a massless link)";
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(in.I_cog).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, moments.cwiseAbs().maxCoeff());
  if (moments.minCoeff() < -tol) return "<inertia> is not positive semi-definite (a principal moment is negative)";
  return "";
}

}  // namespace

struct RobotModel::Impl {
  ModelSpec spec;
  std::vector<JointLimits> limits;
  std::vector<LinkInfo> links;  // base first, then one per KDL segment
  KDL::Chain chain;
  // Number of chain segments up to and including each frame (KDL's `segmentNr`).
  int seg_flange = 0, seg_sensor = 0, seg_tip = 0;
  double hand_mass = 0;
  Eigen::Vector3d hand_cog_E = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_S_E = Eigen::Isometry3d::Identity();

  // Solvers keep a reference to `chain`: Impl lives on the heap and never moves.
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  std::unique_ptr<KDL::ChainDynParam> dyn;
  // Scratch space, sized once so queries do not allocate.
  mutable KDL::JntArray q_kdl, qd_kdl, tau_kdl;
  mutable KDL::Jacobian J_kdl;
  mutable KDL::JntSpaceInertiaMatrix M_kdl;
  mutable std::vector<KDL::Frame> frames;

  // Solvers and scratch space for `chain` (after it is complete).
  void make_solvers() {
    fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    jac = std::make_unique<KDL::ChainJntToJacSolver>(chain);
    const Eigen::Vector3d& g = spec.gravity_B;
    dyn = std::make_unique<KDL::ChainDynParam>(chain, KDL::Vector(g.x(), g.y(), g.z()));
    q_kdl.resize(kJoints);
    qd_kdl.resize(kJoints);
    tau_kdl.resize(kJoints);
    J_kdl.resize(kJoints);
    M_kdl.resize(kJoints);
    frames.resize(chain.getNrOfSegments());
  }

  void load_q(const Vector6& q) const {
    for (int i = 0; i < kJoints; ++i) q_kdl(i) = q(i);
  }
  int segments_for(Frame frame) const {
    switch (frame) {
      case Frame::Flange:
        return seg_flange;
      case Frame::Sensor:
        return seg_sensor;
      case Frame::Tip:
        break;
    }
    return seg_tip;
  }
};

RobotModel::RobotModel(const ModelSpec& spec) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.spec = spec;
  const std::string& path = spec.urdf_path;
  const std::string xml = read_file(path);
  const XmlLines lines(xml);
  if (lines.syntax_error()) fail(path, lines.syntax_message());

  urdf::ModelInterfaceSharedPtr urdf_model;
  {
    ConsoleCapture capture;
    urdf_model = urdf::parseURDF(xml);
    if (!urdf_model || capture.had_errors()) {
      const std::string why = capture.text().empty() ? std::string("urdfdom rejected the model") : capture.text();
      fail(path, lines.locate(why) + why);
    }
  }

  // Walk from the tip up to the base, then convert that path (base first) into KDL segments.
  const std::string& base = spec.base_link;
  const std::string& tip = spec.tip_link;
  if (!urdf_model->getLink(base)) fail(path, "base link '" + base + "' not found (ModelSpec::base_link)");
  urdf::LinkConstSharedPtr tip_link = urdf_model->getLink(tip);
  if (!tip_link) fail(path, "tip link '" + tip + "' not found (ModelSpec::tip_link)");
  std::vector<urdf::LinkConstSharedPtr> path_links;  // tip first
  std::vector<urdf::LinkSharedPtr> all_links;
  urdf_model->getLinks(all_links);
  for (urdf::LinkConstSharedPtr l = tip_link; l->name != base; l = l->getParent()) {
    if (!l->getParent()) {
      fail(path, "link '" + tip + "' is not below base link '" + base + "': the root of its tree is '" + l->name + "'");
    }
    // A path longer than the model has links has come round to a link it passed: a kinematic loop.
    if (path_links.size() > all_links.size()) {
      // The links hold each other round the loop: cut those references, or the model never frees.
      for (const auto& link : all_links) {
        link->child_links.clear();
        link->child_joints.clear();
        link->parent_joint.reset();
      }
      fail(path, "link '" + tip + "' is in a kinematic loop (its parents lead back to link '" + l->name +
                     "'), not below base link '" + base + "'");
    }
    path_links.push_back(l);
  }
  std::reverse(path_links.begin(), path_links.end());

  m.links.push_back(LinkInfo{base, "", "root", -1});
  int n_moving = 0;
  for (const urdf::LinkConstSharedPtr& link : path_links) {
    const urdf::JointConstSharedPtr& joint = link->parent_joint;
    const int line = lines.line_of("joint", joint->name);
    const std::string where =
        (line > 0 ? "line " + std::to_string(line) + " " : std::string()) + "joint '" + joint->name + "': ";
    const KDL::Frame F_parent_joint = to_kdl(joint->parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::Fixed);
    int joint_index = -1;
    if (joint->type != urdf::Joint::FIXED) {
      if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS &&
          joint->type != urdf::Joint::PRISMATIC) {
        fail(path, where + "type '" + joint_type_name(joint->type) +
                       "' is not supported on the chain (expected revolute, continuous, prismatic or fixed)");
      }
      const KDL::Vector axis_joint(joint->axis.x, joint->axis.y, joint->axis.z);
      const double norm = axis_joint.Norm();
      if (!(norm > 1e-9)) fail(path, where + "<axis> is zero (expected a direction, e.g. xyz=\"0 0 1\")");
      // KDL wants the joint's origin and axis in the parent frame; the segment's tip frame is the joint
      // frame, so the segment pose is F_parent_joint * motion(q) about the local axis.
      const KDL::Vector axis_parent = F_parent_joint.M * (axis_joint / norm);
      kdl_joint = KDL::Joint(joint->name, F_parent_joint.p, axis_parent,
                             joint->type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
      JointLimits lim;
      lim.name = joint->name;
      if (joint->type == urdf::Joint::CONTINUOUS) {
        lim.lower_rad = -std::numeric_limits<double>::infinity();
        lim.upper_rad = std::numeric_limits<double>::infinity();
      }
      if (joint->limits) {
        if (joint->type != urdf::Joint::CONTINUOUS) {
          lim.lower_rad = joint->limits->lower;
          lim.upper_rad = joint->limits->upper;
        }
        lim.velocity_rad_s = joint->limits->velocity;
        lim.effort_Nm = joint->limits->effort;
      }
      if (lim.lower_rad > lim.upper_rad)
        fail(path, where + "<limit> lower " + std::to_string(lim.lower_rad) + " is above upper " +
                       std::to_string(lim.upper_rad));
      if (lim.velocity_rad_s < 0 || lim.effort_Nm < 0) fail(path, where + "<limit> velocity and effort must be >= 0");
      m.limits.push_back(lim);
      joint_index = n_moving++;
    }
    LinkInertial inertial = inertial_of(*link);
    if (const std::string why = inertial_problem(*link, inertial, joint->type != urdf::Joint::FIXED); !why.empty()) {
      const int link_line = lines.line_of("link", link->name);
      fail(path, (link_line > 0 ? "line " + std::to_string(link_line) + " " : std::string()) + "link '" + link->name +
                     "': " + why);
    }
    if (link->name == tip && spec.hand_mass_kg >= 0.0) {
      // The hand is configuration: its mass and CoG replace the URDF's, and its rotational inertia
      // about the CoG scales with the mass (same shape, different density).
      const double scale = inertial.mass > 0 ? spec.hand_mass_kg / inertial.mass : 0.0;
      inertial.I_cog *= scale;
      inertial.mass = spec.hand_mass_kg;
      inertial.cog = spec.hand_cog_E;
    }
    if (link->name == tip) {
      m.hand_mass = inertial.mass;
      m.hand_cog_E = inertial.cog;
    }
    m.chain.addSegment(KDL::Segment(link->name, kdl_joint, F_parent_joint, to_kdl(inertial)));
    m.links.push_back(LinkInfo{link->name, joint->name, joint_type_name(joint->type), joint_index});
  }
  if (n_moving != kJoints) {
    fail(path, "the chain '" + base + "' -> '" + tip + "' has " + std::to_string(n_moving) +
                   " moving joints (expected " + std::to_string(kJoints) + ")");
  }

  auto segments_to = [&](const std::string& name, const char* field) {
    if (name.empty()) return static_cast<int>(m.chain.getNrOfSegments());
    for (std::size_t i = 1; i < m.links.size(); ++i) {
      if (m.links[i].link == name) return static_cast<int>(i);
    }
    fail(path, std::string("link '") + name + "' (ModelSpec::" + field + ") is not on the chain '" + base + "' -> '" +
                   tip + "'");
  };
  m.seg_flange = segments_to(spec.flange_link, "flange_link");
  m.seg_sensor = segments_to(spec.sensor_link, "sensor_link");
  m.seg_tip = static_cast<int>(m.chain.getNrOfSegments());
  if (m.seg_flange > m.seg_sensor) {
    fail(path, "flange link '" + spec.flange_link + "' lies beyond sensor link '" + spec.sensor_link + "'");
  }

  m.make_solvers();

  // T_S_E from the fixed segments between sensor and tip (q does not matter there).
  KDL::Frame T_S_E = KDL::Frame::Identity();
  for (int s = m.seg_sensor; s < m.seg_tip; ++s) T_S_E = T_S_E * m.chain.getSegment(s).pose(0.0);
  for (int s = m.seg_sensor; s < m.seg_tip; ++s) {
    if (m.chain.getSegment(s).getJoint().getType() != KDL::Joint::Fixed) {
      fail(path, "joint '" + m.chain.getSegment(s).getJoint().getName() +
                     "' between the sensor and the tip moves (expected fixed joints after the sensor)");
    }
  }
  m.T_S_E = to_eigen(T_S_E);
}

RobotModel::RobotModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

RobotModel RobotModel::with_hand_mass(double mass_kg) const {
  const Impl& m = *impl_;
  if (!(mass_kg >= 0.0) || (mass_kg > 0.0 && !(m.hand_mass > 0.0)))
    throw ModelError("with_hand_mass: expected a mass >= 0 kg (and a hand with mass to scale), got " +
                     std::to_string(mass_kg));
  auto copy = std::make_unique<Impl>();
  copy->spec = m.spec;
  copy->spec.hand_mass_kg = mass_kg;
  copy->spec.hand_cog_E = m.hand_cog_E;
  copy->limits = m.limits;
  copy->links = m.links;
  copy->seg_flange = m.seg_flange;
  copy->seg_sensor = m.seg_sensor;
  copy->seg_tip = m.seg_tip;
  copy->hand_mass = mass_kg;
  copy->hand_cog_E = m.hand_cog_E;
  copy->T_S_E = m.T_S_E;
  const unsigned n = m.chain.getNrOfSegments();
  for (unsigned i = 0; i < n; ++i) {
    KDL::Segment seg = m.chain.getSegment(i);
    // The tip segment is the hand: same CoG, inertia scaled with the mass (as the constructor does).
    if (i + 1 == n) seg.setInertia((m.hand_mass > 0.0 ? mass_kg / m.hand_mass : 0.0) * seg.getInertia());
    copy->chain.addSegment(seg);
  }
  copy->make_solvers();
  return RobotModel(std::move(copy));
}

RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

const ModelSpec& RobotModel::spec() const { return impl_->spec; }
const std::vector<JointLimits>& RobotModel::joint_limits() const { return impl_->limits; }
const std::vector<LinkInfo>& RobotModel::links() const { return impl_->links; }

Eigen::Vector3d RobotModel::link_cog(std::size_t link) const {
  if (link == 0 || link >= impl_->links.size()) return Eigen::Vector3d::Zero();  // the base is no segment
  const KDL::Vector c = impl_->chain.getSegment(static_cast<unsigned>(link - 1)).getInertia().getCOG();
  return Eigen::Vector3d(c.x(), c.y(), c.z());
}

std::vector<std::string> RobotModel::link_names() const {
  std::vector<std::string> names;
  names.reserve(impl_->links.size());
  for (const LinkInfo& l : impl_->links) names.push_back(l.link);
  return names;
}

void RobotModel::link_poses(const Vector6& q, std::vector<Eigen::Isometry3d>& out) const {
  const Impl& m = *impl_;
  m.load_q(q);
  m.fk->JntToCart(m.q_kdl, m.frames, static_cast<int>(m.frames.size()));
  out.resize(m.links.size());
  out[0] = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < m.frames.size(); ++i) out[i + 1] = to_eigen(m.frames[i]);
}

double RobotModel::hand_mass_kg() const { return impl_->hand_mass; }
Eigen::Vector3d RobotModel::hand_cog_E() const { return impl_->hand_cog_E; }
Eigen::Vector3d RobotModel::hand_cog_S() const { return impl_->T_S_E * impl_->hand_cog_E; }
Eigen::Isometry3d RobotModel::T_S_E() const { return impl_->T_S_E; }

Eigen::Isometry3d RobotModel::pose(Frame frame, const Vector6& q) const {
  const Impl& m = *impl_;
  m.load_q(q);
  KDL::Frame f;
  m.fk->JntToCart(m.q_kdl, f, m.segments_for(frame));
  return to_eigen(f);
}

Matrix6 RobotModel::jacobian(Frame frame, const Vector6& q) const {
  const Impl& m = *impl_;
  m.load_q(q);
  // KDL's Jacobian: reference point at the frame's origin, base-frame axes, linear rows first.
  m.jac->JntToJac(m.q_kdl, m.J_kdl, m.segments_for(frame));
  return m.J_kdl.data;
}

Vector6 RobotModel::gravity(const Vector6& q) const {
  const Impl& m = *impl_;
  m.load_q(q);
  m.dyn->JntToGravity(m.q_kdl, m.tau_kdl);
  return m.tau_kdl.data;
}

Matrix6 RobotModel::mass(const Vector6& q) const {
  const Impl& m = *impl_;
  m.load_q(q);
  m.dyn->JntToMass(m.q_kdl, m.M_kdl);
  return m.M_kdl.data;
}

const KDL::Chain& RobotModel::kdl_chain() const { return impl_->chain; }

Vector6 RobotModel::coriolis(const Vector6& q, const Vector6& qd) const {
  const Impl& m = *impl_;
  m.load_q(q);
  for (int i = 0; i < kJoints; ++i) m.qd_kdl(i) = qd(i);
  m.dyn->JntToCoriolis(m.q_kdl, m.qd_kdl, m.tau_kdl);
  return m.tau_kdl.data;
}

}  // namespace haptel::model
