// `haptel inspect` as a library function: it builds the same RobotModel the runtime uses, so what it
// prints is what the controller and the estimators compute.
#include "model/inspect.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "model/robot_model.hpp"

namespace haptel::model {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

void print_text(const RobotModel& model, const InspectOptions& options, const Vector6& q, std::ostream& out) {
  const auto flags = out.flags();
  const auto precision = out.precision();
  out << "URDF: " << options.urdf << "\n";
  const auto& links = model.links();
  out << "Chain " << links.front().link << " -> " << links.back().link << " (" << links.size() << " links, " << kJoints
      << " moving joints):\n";
  for (std::size_t i = 0; i < links.size(); ++i) {
    const LinkInfo& l = links[i];
    out << "  " << std::setw(2) << i << "  " << std::left << std::setw(18) << l.link;
    if (l.joint.empty()) {
      out << "(base)";
    } else {
      out << "<- " << std::setw(24) << l.joint << std::setw(11) << l.joint_type;
      if (l.joint_index >= 0) out << "q" << (l.joint_index + 1);
    }
    out << std::right << "\n";
  }
  out << "Joint limits:\n";
  out << "  " << std::left << std::setw(24) << "joint" << std::right << std::setw(13) << "lower [rad]" << std::setw(13)
      << "upper [rad]" << std::setw(18) << "velocity [rad/s]" << std::setw(14) << "effort [N.m]"
      << "\n";
  out << std::fixed << std::setprecision(4);
  for (const JointLimits& lim : model.joint_limits()) {
    out << "  " << std::left << std::setw(24) << lim.name << std::right << std::setw(13) << lim.lower_rad
        << std::setw(13) << lim.upper_rad << std::setw(18) << lim.velocity_rad_s << std::setw(14) << lim.effort_Nm
        << "\n";
  }
  out << std::setprecision(6);
  out << "q [rad]:";
  for (int i = 0; i < kJoints; ++i) out << " " << q(i);
  out << "\n";

  const Eigen::Isometry3d T_B_tip = model.pose(Frame::Tip, q);
  const Eigen::Quaterniond quat(T_B_tip.linear());
  out << "Tip pose T_" << links.front().link << "_" << links.back().link << ":\n";
  out << "  position [m]:            " << T_B_tip.translation().transpose() << "\n";
  out << "  quaternion (x y z w):    " << quat.x() << " " << quat.y() << " " << quat.z() << " " << quat.w() << "\n";
  out << "  rotation matrix (columns = tip axes in base):\n";
  for (int r = 0; r < 3; ++r) out << "    " << T_B_tip.linear().row(r) << "\n";
  out << "Jacobian of the tip origin (base frame; rows vx vy vz [m/s] wx wy wz [rad/s] per rad/s):\n";
  const Matrix6 J = model.jacobian(Frame::Tip, q);
  for (int r = 0; r < 6; ++r) {
    out << "   ";
    for (int c = 0; c < 6; ++c) out << " " << std::setw(10) << J(r, c);
    out << "\n";
  }
  out << "Gravity torques g(q) [N.m] (torques that hold the arm, everything up to the tip):\n  ";
  out << model.gravity(q).transpose() << "\n";
  out.flags(flags);
  out.precision(precision);
}

void print_json(const RobotModel& model, const Vector6& q, std::ostream& out) {
  using nlohmann::ordered_json;
  const Eigen::Isometry3d T_B_tip = model.pose(Frame::Tip, q);
  const Eigen::Quaterniond quat(T_B_tip.linear());
  const Matrix6 J = model.jacobian(Frame::Tip, q);
  const Vector6 g = model.gravity(q);
  ordered_json j;
  j["tip"] = model.links().back().link;
  j["base"] = model.links().front().link;
  j["position"] = {T_B_tip.translation().x(), T_B_tip.translation().y(), T_B_tip.translation().z()};
  j["quaternion"] = {quat.x(), quat.y(), quat.z(), quat.w()};
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < 6; ++r) {
    ordered_json row = ordered_json::array();
    for (int c = 0; c < 6; ++c) row.push_back(J(r, c));
    rows.push_back(row);
  }
  j["jacobian"] = rows;
  j["gravity"] = ordered_json::array();
  for (int i = 0; i < kJoints; ++i) j["gravity"].push_back(g(i));
  j["q"] = ordered_json::array();
  for (int i = 0; i < kJoints; ++i) j["q"].push_back(q(i));
  ordered_json links = ordered_json::array();
  for (const LinkInfo& l : model.links()) {
    links.push_back({{"link", l.link}, {"joint", l.joint}, {"type", l.joint_type}, {"joint_index", l.joint_index}});
  }
  j["links"] = links;
  ordered_json limits = ordered_json::array();
  for (const JointLimits& lim : model.joint_limits()) {
    // Continuous joints have infinite position limits: JSON has no infinity, so they print as null.
    auto finite_or_null = [](double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); };
    limits.push_back({{"joint", lim.name},
                      {"lower", finite_or_null(lim.lower_rad)},
                      {"upper", finite_or_null(lim.upper_rad)},
                      {"velocity", lim.velocity_rad_s},
                      {"effort", lim.effort_Nm}});
  }
  j["limits"] = limits;
  out << j.dump(2) << "\n";
}

}  // namespace

bool parse_joint_list(const std::string& text, std::vector<double>& values, std::string& error) {
  values.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item = trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    char* end = nullptr;
    errno = 0;
    const double v = item.empty() ? 0.0 : std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || errno == ERANGE || !std::isfinite(v)) {
      error = "joint value " + std::to_string(values.size() + 1) + " ('" + item + "') is not a number";
      return false;
    }
    values.push_back(v);
    if (comma == std::string::npos) return true;
    start = comma + 1;
  }
}

int run_inspect(const InspectOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.q.empty() && options.q.size() != static_cast<std::size_t>(kJoints)) {
    err << "haptel inspect: --q needs " << kJoints << " joint values (rad), got " << options.q.size() << "\n";
    return 2;
  }
  Vector6 q = Vector6::Zero();
  for (std::size_t i = 0; i < options.q.size(); ++i) q(static_cast<int>(i)) = options.q[i];

  ModelSpec spec;
  spec.urdf_path = options.urdf;
  spec.tip_link = options.tip;
  // Only the tip is inspected, so the flange and sensor need not be on the chain (e.g. --tip tool0).
  spec.flange_link.clear();
  spec.sensor_link.clear();
  try {
    const RobotModel model(spec);
    if (options.json) {
      print_json(model, q, out);
    } else {
      print_text(model, options, q, out);
    }
  } catch (const ModelError& e) {
    err << "haptel inspect: " << e.what() << "\n";
    return 2;
  }
  return 0;
}

}  // namespace haptel::model
