#include "calib/calibrate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace haptel::calib {

namespace {

std::string joint_list(const Vector6& v) {
  std::ostringstream s;
  s << std::setprecision(6);
  for (int i = 0; i < 6; ++i) s << (i ? "," : "") << v[i];
  return s.str();
}

}  // namespace

Clearance planned_clearance(truth::GroundTruth& truth, const Excitation& motion, double step_s) {
  Clearance c;
  c.distance_m = std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= motion.end_s() + 1e-9; t += step_s) {
    truth.update(motion.position(t), {});
    const auto& links = truth.links();
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (links[i].nearest_object < 0 || !(links[i].min_distance < c.distance_m)) continue;
      c.distance_m = links[i].min_distance;
      c.link = truth.link_names()[i];
      c.object = truth.world().object_name(links[i].nearest_object);
      c.t_s = t;
    }
  }
  return c;
}

CalibrationResult calibrate(plugin::BackendInstance& backend, double period_s, const model::RobotModel& model,
                            truth::GroundTruth& truth, const CalibrationOptions& options) {
  struct StopOnExit {
    plugin::BackendInstance& b;
    bool armed = true;
    ~StopOnExit() {
      if (armed) b.stop();
    }
  } stop_guard{backend};

  haptel_robot_state state{};
  state.struct_size = sizeof state;
  auto read = [&] {
    const haptel_status st = backend.read_state(state);
    if (st != HAPTEL_OK)
      throw CalibrationError("calibration: read_state [" + std::string(plugin::status_name(st)) +
                             "]: " + backend.last_error());
    if (state.safety_mode != HAPTEL_SAFETY_NORMAL)
      throw CalibrationError(std::string("calibration: the robot stopped (safety mode ") +
                             std::to_string(state.safety_mode) + "): " + state.safety_detail);
  };
  read();
  const Vector6 q_start = Eigen::Map<const Vector6>(state.q);
  CalibrationResult result;
  result.kind = options.kind;
  SwingTerms terms;
  if (options.kind == ExcitationKind::Fourier) {
    const FourierDesign design = design_fourier_excitation(model, options.excitation, options.fourier);
    terms = design.terms;
    result.excitation_condition = design.condition;
  }
  const Excitation motion = options.kind == ExcitationKind::Fourier ? Excitation(options.excitation, q_start, terms)
                                                                    : Excitation(options.excitation, q_start);

  const Clearance clearance = planned_clearance(truth, motion, 0.02);
  result.min_clearance_m = clearance.distance_m;
  if (clearance.distance_m < options.clearance_m) {
    char what[96];
    if (clearance.distance_m < 0.0)
      std::snprintf(what, sizeof what, "%.1f cm into", -clearance.distance_m * 100.0);
    else
      std::snprintf(what, sizeof what, "within %.1f cm of", clearance.distance_m * 100.0);
    char when[96];
    std::snprintf(when, sizeof when, " at t = %.2f s (need %.1f cm clearance)", clearance.t_s,
                  options.clearance_m * 100.0);
    throw CalibrationError("calibration: the planned motion would bring link '" + clearance.link + "' " + what + " '" +
                           clearance.object + "'" + when +
                           ": change --home/--amplitude or clear the workspace; nothing moved");
  }

  std::vector<CalibrationSample> samples;
  samples.reserve(static_cast<std::size_t>(motion.end_s() / period_s) + 16);
  std::array<haptel_true_contact, 16> contacts{};
  const double t0 = static_cast<double>(state.t_ns) * 1e-9;
  for (;;) {
    const double t = static_cast<double>(state.t_ns) * 1e-9 - t0;
    const Vector6 q = Eigen::Map<const Vector6>(state.q);
    const double tracking = (motion.position(t) - q).cwiseAbs().maxCoeff();
    result.max_tracking_error_rad = std::max(result.max_tracking_error_rad, tracking);
    if (tracking > options.max_tracking_error_rad)
      throw CalibrationError("calibration: tracking error " + std::to_string(tracking) +
                             " rad at t = " + std::to_string(t) + " s (limit " +
                             std::to_string(options.max_tracking_error_rad) + " rad): is the arm blocked?");
    if (backend.has_true_contacts()) {
      const uint32_t n = backend.true_contacts(contacts.data(), static_cast<uint32_t>(contacts.size()));
      if (n > 0)
        throw CalibrationError("calibration: the robot touched '" + std::string(contacts[0].other) + "' with link '" +
                               contacts[0].link + "' at t = " + std::to_string(t) + " s");
    }
    if (motion.swinging(t)) {
      CalibrationSample s;
      s.t_s = t;
      s.q = q;
      s.qd = Eigen::Map<const Vector6>(state.qd);
      s.current_A = Eigen::Map<const Vector6>(state.current_A);
      s.w_S = Eigen::Map<const Vector6>(state.w_S);
      samples.push_back(s);
    }
    if (t > motion.end_s()) break;
    haptel_robot_command cmd{};
    cmd.struct_size = sizeof cmd;
    cmd.mode = HAPTEL_CMD_JOINT_VELOCITY;
    cmd.t_ns = state.t_ns;
    const Vector6 qd_cmd = motion.command(t + period_s, q);
    for (int j = 0; j < 6; ++j) cmd.qd[j] = qd_cmd[j];
    const haptel_status ws = backend.write_command(cmd);
    if (ws != HAPTEL_OK)
      throw CalibrationError("calibration: write_command [" + std::string(plugin::status_name(ws)) +
                             "]: " + backend.last_error());
    ++result.cycles;
    read();
  }
  stop_guard.armed = false;
  haptel_robot_command hold{};
  hold.struct_size = sizeof hold;
  hold.mode = HAPTEL_CMD_HOLD;
  hold.t_ns = state.t_ns;
  if (backend.write_command(hold) != HAPTEL_OK) backend.stop();
  result.hand = fit_hand_payload(model, samples, options.payload);
  result.hand_cog_E = model.T_S_E().inverse() * result.hand.cog_S;
  result.fit = fit_joint_model(model, result.hand, samples, options.fit);
  result.samples = std::move(samples);
  return result;
}

CalibrationOptions dynamic_identification(CalibrationOptions o) {
  o.kind = ExcitationKind::Fourier;
  o.excitation.duration_s = std::max(o.excitation.duration_s, 240.0);
  // Above the series' top harmonic (0.6 Hz), below the soft hand's ringing and the 62.5 Hz Nyquist of 8 ms.
  o.fit.signal_filter_hz = 2.0;
  // A fitted K_τ replaces the config's where its standard error is at most 2 %, the accuracy asked of it:
  // the config's value may be tens of per cent off (a second-hand robot's own motors).
  o.fit.max_k_tau_se = 0.02;
  o.fit.fit_rotor_inertia = true;
  o.fit.hand_from_payload = true;
  o.payload.max_accel = 0.0;
  o.payload.filter_hz = o.fit.signal_filter_hz;
  return o;
}

std::vector<std::pair<std::string, std::string>> calibration_values(const JointFit& fit) {
  return {{"estimation.k_tau", joint_list(fit.k_tau)},
          {"estimation.friction_L", joint_list(fit.friction_L)},
          {"estimation.friction_viscous", joint_list(fit.friction_viscous)}};
}

std::vector<std::pair<std::string, std::string>> payload_values(const CalibrationResult& r) {
  std::ostringstream mass, cog;
  mass << std::setprecision(6) << r.hand.mass_kg;
  cog << std::setprecision(6) << r.hand_cog_E.x() << "," << r.hand_cog_E.y() << "," << r.hand_cog_E.z();
  return {{"robot.hand_mass", mass.str()}, {"robot.hand_cog", cog.str()}};
}

std::string calibration_yaml(const CalibrationResult& r, const std::string& source) {
  std::ostringstream s;
  s << "# haptel calibrate: the estimator's joint model identified on " << source << "\n"
    << "# " << r.fit.samples << " samples of a " << r.cycles << "-cycle contact-free motion; planned clearance "
    << std::setprecision(3) << r.min_clearance_m * 100.0 << " cm, max tracking error " << r.max_tracking_error_rad
    << " rad\n"
    << "# fit residual RMS per joint (N·m): " << joint_list(r.fit.residual_rms_Nm) << "\n"
    << "# motor torque RMS per joint (N·m): " << joint_list(r.fit.torque_rms_Nm) << "\n"
    << "# K_tau relative standard error per joint: " << joint_list(r.fit.k_tau_se) << "\n"
    << "# friction_L standard error per joint (N·m): " << joint_list(r.fit.friction_L_se) << "\n"
    << "# friction_viscous standard error per joint (N·m·s/rad): " << joint_list(r.fit.friction_viscous_se) << "\n"
    << "# rotor inertia per joint (kg·m², fitted beside K_tau; 0 not fitted): " << joint_list(r.fit.rotor_inertia)
    << "\n"
    << "# excitation: "
    << (r.kind == ExcitationKind::Fourier
            ? "Fourier series per joint, regressor condition numbers " + joint_list(r.excitation_condition)
            : std::string("a sine per joint"))
    << "\n"
    << "# hand on the wrist sensor: " << std::setprecision(4) << r.hand.mass_kg << " kg, CoG in S "
    << r.hand.cog_S.transpose() << " m, sensor offset " << joint_list(r.hand.offset_S) << " (force fit RMS "
    << r.hand.residual_rms_N << " N)\n"
    << "# hand standard errors: mass " << r.hand.mass_se_kg << " kg, CoG " << r.hand.cog_se_m.transpose()
    << " m, sensor offset " << joint_list(r.hand.offset_se) << "\n";
  std::string kept;
  for (int j = 0; j < 6; ++j)
    if (!r.fit.k_tau_fitted[static_cast<std::size_t>(j)]) kept += (kept.empty() ? "" : ", ") + std::to_string(j + 1);
  if (!kept.empty())
    s << "# K_tau of joint(s) " << kept << " kept at the config's value (too little rigid-body torque to identify it;\n"
      << "# their friction is fitted in that K_tau's torque units)\n";
  s << "# Use: haptel run CONFIG --calibration THIS_FILE (or copy the keys into the config's estimation block).\n"
    << "estimation:\n";
  for (const auto& [key, value] : calibration_values(r.fit))
    s << "  " << key.substr(key.find('.') + 1) << ": [" << value << "]\n";
  // The hand the sensor weighed: the gravity compensation's (robot.hand_mass, robot.hand_cog).
  if (r.hand.mass_kg > 0.0) {
    const auto hand = payload_values(r);
    s << "robot:\n  hand_mass: " << hand[0].second << "\n  hand_cog: [" << hand[1].second << "]\n";
  }
  return s.str();
}

}  // namespace haptel::calib
