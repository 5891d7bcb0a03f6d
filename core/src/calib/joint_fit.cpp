#include "calib/joint_fit.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace haptel::calib {

namespace {

// Solves min |A x − y| over the columns in `use` (the others fixed at 0).
Eigen::Vector3d solve_subset(const Eigen::MatrixX3d& A, const Eigen::VectorXd& y, const std::array<bool, 3>& use) {
  std::vector<int> cols;
  for (int c = 0; c < 3; ++c)
    if (use[static_cast<std::size_t>(c)]) cols.push_back(c);
  Eigen::MatrixXd As(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t i = 0; i < cols.size(); ++i) As.col(static_cast<Eigen::Index>(i)) = A.col(cols[i]);
  const Eigen::VectorXd xs = As.colPivHouseholderQr().solve(y);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < cols.size(); ++i) x[cols[i]] = xs[static_cast<Eigen::Index>(i)];
  return x;
}

// Zero-phase low-pass (2nd-order Butterworth, forward then backward) of a uniformly sampled series; each
// pass starts at rest on its first sample, so the ends do not ring.
std::vector<double> filtfilt(const std::vector<double>& x, double corner_hz, double dt) {
  const double K = std::tan(std::numbers::pi * corner_hz * dt), r2 = std::numbers::sqrt2;
  const double norm = 1.0 / (1.0 + r2 * K + K * K);
  const double b0 = K * K * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (K * K - 1.0) * norm, a2 = (1.0 - r2 * K + K * K) * norm;
  auto pass = [&](std::vector<double>& v) {
    double x1 = v.front(), x2 = v.front(), y1 = v.front(), y2 = v.front();
    for (double& s : v) {
      const double y = b0 * s + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
      x2 = x1, x1 = s, y2 = y1, y1 = y;
      s = y;
    }
  };
  std::vector<double> y = x;
  pass(y);
  std::reverse(y.begin(), y.end());
  pass(y);
  std::reverse(y.begin(), y.end());
  return y;
}

// filtfilt of each of the six components of a series, in place.
void filtfilt_each(std::vector<Vector6>& series, double corner_hz, double dt) {
  std::vector<double> v(series.size());
  for (int c = 0; c < 6; ++c) {
    for (std::size_t k = 0; k < series.size(); ++k) v[k] = series[k][c];
    v = filtfilt(v, corner_hz, dt);
    for (std::size_t k = 0; k < series.size(); ++k) series[k][c] = v[k];
  }
}

// The q̇ that q̈ is differentiated from: the measured one, or low-passed (JointFitSettings::qdd_filter_hz).
std::vector<Vector6> velocities_for_acceleration(const std::vector<CalibrationSample>& samples, double corner_hz) {
  std::vector<Vector6> out;
  for (const auto& s : samples) out.push_back(s.qd);
  if (!(corner_hz > 0.0) || samples.size() < 2) return out;
  const double dt = (samples.back().t_s - samples.front().t_s) / static_cast<double>(samples.size() - 1);
  if (!(dt > 0.0) || !(corner_hz < 0.5 / dt))
    throw CalibrationError("calibration: the q̈ filter's corner must lie below half the sampling rate");
  filtfilt_each(out, corner_hz, dt);
  return out;
}

// The model with the identified payload as its hand: mass and CoG from the sensor (CoG given in S, the
// model wants it in the tip frame E), the URDF hand's rotational inertia scaled to that mass.
model::RobotModel with_payload(const model::RobotModel& model, const HandPayload& hand) {
  if (!(hand.mass_kg > 0.0)) throw CalibrationError("calibration: the payload's mass must be positive");
  model::ModelSpec spec = model.spec();
  spec.hand_mass_kg = hand.mass_kg;
  spec.hand_cog_E = model.T_S_E().inverse() * hand.cog_S;
  return model::RobotModel(spec);
}

}  // namespace

HandPayload fit_hand_payload(const model::RobotModel& model, const std::vector<CalibrationSample>& samples) {
  return fit_hand_payload(model, samples, HandPayloadSettings{});
}

HandPayload fit_hand_payload(const model::RobotModel& model, const std::vector<CalibrationSample>& samples,
                             const HandPayloadSettings& settings) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  if (n < 50) throw CalibrationError("calibration: " + std::to_string(n) + " samples are too few to identify the hand");
  const double dt = (samples.back().t_s - samples.front().t_s) / static_cast<double>(n - 1);
  const bool filter = settings.filter_hz > 0.0;
  if (filter && !(dt > 0.0 && settings.filter_hz < 0.5 / dt))
    throw CalibrationError("calibration: the payload filter's corner must lie below half the sampling rate");
  // S's acceleration at every sample (the model's kinematics on the measured q, q̇, central differences
  // of the filtered velocity): with `max_accel` only the quasi-static samples are fitted.
  std::vector<bool> use(static_cast<std::size_t>(n), true);
  if (settings.max_accel > 0.0) {
    std::vector<Vector6> V_B(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) {
      const CalibrationSample& s = samples[static_cast<std::size_t>(k)];
      V_B[static_cast<std::size_t>(k)] = model.jacobian(model::Frame::Sensor, s.q) * s.qd;
    }
    if (filter) filtfilt_each(V_B, settings.filter_hz, dt);
    for (Eigen::Index k = 0; k < n; ++k) {
      const auto i0 = static_cast<std::size_t>(std::max<Eigen::Index>(0, k - 1));
      const auto i1 = static_cast<std::size_t>(std::min<Eigen::Index>(n - 1, k + 1));
      const double span = samples[i1].t_s - samples[i0].t_s;
      const Vector6 dV = span > 0.0 ? Vector6((V_B[i1] - V_B[i0]) / span) : Vector6::Zero();
      // The hand's CoG lies within ~0.1 m of S: α · 0.1 m counts like a linear acceleration.
      const double a = dV.head<3>().norm() + 0.1 * dV.tail<3>().norm() +
                       0.1 * V_B[static_cast<std::size_t>(k)].tail<3>().squaredNorm();
      use[static_cast<std::size_t>(k)] = a <= settings.max_accel;
    }
  }
  // Unknowns x = [offset_f (3), offset_m (3), m, m c (3)].
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * n, 10);
  Eigen::VectorXd y(6 * n);
  const Eigen::Vector3d g_B = model.spec().gravity_B;
  for (Eigen::Index k = 0; k < n; ++k) {
    const CalibrationSample& s = samples[static_cast<std::size_t>(k)];
    const Eigen::Vector3d g_S = model.pose(model::Frame::Sensor, s.q).linear().transpose() * g_B;
    Eigen::Matrix3d g_cross;
    g_cross << 0, -g_S.z(), g_S.y(), g_S.z(), 0, -g_S.x(), -g_S.y(), g_S.x(), 0;
    A.block<3, 3>(6 * k, 0).setIdentity();
    A.block<3, 1>(6 * k, 6) = g_S;
    A.block<3, 3>(6 * k + 3, 3).setIdentity();
    A.block<3, 3>(6 * k + 3, 7) = -g_cross;  // (m c) × g_S = −g_S × (m c)
    y.segment<6>(6 * k) = s.w_S;
  }
  if (filter) {
    auto filter_rows = [&](auto&& get) {
      for (int r = 0; r < 6; ++r) {
        std::vector<double> v(static_cast<std::size_t>(n));
        for (Eigen::Index k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] = get(6 * k + r);
        v = filtfilt(v, settings.filter_hz, dt);
        for (Eigen::Index k = 0; k < n; ++k) get(6 * k + r) = v[static_cast<std::size_t>(k)];
      }
    };
    for (int c = 0; c < 10; ++c) filter_rows([&](Eigen::Index i) -> double& { return A(i, c); });
    filter_rows([&](Eigen::Index i) -> double& { return y[i]; });
  }
  if (settings.max_accel > 0.0) {
    const auto kept = static_cast<Eigen::Index>(std::count(use.begin(), use.end(), true));
    if (kept < 50)
      throw CalibrationError("calibration: " + std::to_string(kept) +
                             " quasi-static samples are too few to identify the hand (raise the payload's max_accel)");
    Eigen::MatrixXd As(6 * kept, 10);
    Eigen::VectorXd ys(6 * kept);
    Eigen::Index row = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      if (!use[static_cast<std::size_t>(k)]) continue;
      As.middleRows<6>(6 * row) = A.middleRows<6>(6 * k);
      ys.segment<6>(6 * row) = y.segment<6>(6 * k);
      ++row;
    }
    A = std::move(As);
    y = std::move(ys);
  }
  const Eigen::Index m_rows = A.rows() / 6;
  // Least squares with the force and moment rows weighted by their own residual variance (N vs N·m),
  // from an unweighted first pass.
  auto row_variances = [&](const Eigen::VectorXd& r, double& var_f, double& var_m) {
    double sq_f = 0.0, sq_m = 0.0;
    for (Eigen::Index k = 0; k < m_rows; ++k) {
      sq_f += r.segment<3>(6 * k).squaredNorm();
      sq_m += r.segment<3>(6 * k + 3).squaredNorm();
    }
    var_f = std::max(1e-12, sq_f / static_cast<double>(3 * m_rows));
    var_m = std::max(1e-12, sq_m / static_cast<double>(3 * m_rows));
  };
  double var_f = 1.0, var_m = 1.0;
  row_variances(A * A.colPivHouseholderQr().solve(y) - y, var_f, var_m);
  Eigen::MatrixXd Aw = A;
  Eigen::VectorXd yw = y;
  for (Eigen::Index k = 0; k < m_rows; ++k) {
    Aw.middleRows<3>(6 * k) /= std::sqrt(var_f);
    yw.segment<3>(6 * k) /= std::sqrt(var_f);
    Aw.middleRows<3>(6 * k + 3) /= std::sqrt(var_m);
    yw.segment<3>(6 * k + 3) /= std::sqrt(var_m);
  }
  const Eigen::VectorXd x = Aw.colPivHouseholderQr().solve(yw);
  HandPayload p;
  p.offset_S = x.head<6>();
  p.mass_kg = x[6];
  if (!(p.mass_kg > 0.0))
    throw CalibrationError("calibration: the wrist sensor shows no hand weight (fitted mass " +
                           std::to_string(p.mass_kg) + " kg): is the sensor connected and the wrist turning?");
  p.cog_S = x.tail<3>() / p.mass_kg;
  const Eigen::VectorXd r = A * x - y;
  double force_sq = 0.0;
  for (Eigen::Index k = 0; k < m_rows; ++k) force_sq += r.segment<3>(6 * k).squaredNorm();
  p.residual_rms_N = std::sqrt(force_sq / static_cast<double>(3 * m_rows));
  const double sigma2 = (Aw * x - yw).squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, 6 * m_rows - 10));
  const double scale2 = filter ? std::max(1.0, 1.0 / (2.0 * settings.filter_hz * dt)) : 1.0;
  const Eigen::MatrixXd cov = scale2 * sigma2 * (Aw.transpose() * Aw).inverse();
  for (int i = 0; i < 6; ++i) p.offset_se[i] = std::sqrt(std::max(0.0, cov(i, i)));
  p.mass_se_kg = std::sqrt(std::max(0.0, cov(6, 6)));
  for (int i = 0; i < 3; ++i) {
    // c = h / m to first order: var c_i = (var h_i − 2 c_i cov(h_i, m) + c_i² var m) / m².
    const double ci = p.cog_S[i];
    const double v = cov(7 + i, 7 + i) - 2.0 * ci * cov(7 + i, 6) + ci * ci * cov(6, 6);
    p.cog_se_m[i] = std::sqrt(std::max(0.0, v)) / p.mass_kg;
  }
  return p;
}

JointFit fit_joint_model(const model::RobotModel& model, const Vector6& offset_S,
                         const std::vector<CalibrationSample>& samples, const JointFitSettings& settings) {
  if (settings.hand_from_payload)
    throw CalibrationError("calibration: hand_from_payload needs the identified hand (fit_hand_payload)");
  HandPayload hand;
  hand.offset_S = offset_S;
  return fit_joint_model(model, hand, samples, settings);
}

JointFit fit_joint_model(const model::RobotModel& model, const HandPayload& hand,
                         const std::vector<CalibrationSample>& samples, const JointFitSettings& settings) {
  const Vector6& offset_S = hand.offset_S;
  const bool payload = settings.hand_from_payload;
  // The rigid body the motors move: the arm alone (the sensor gives the hand's load) or the arm with the
  // identified payload.
  const model::RobotModel arm = payload ? with_payload(model, hand) : model.with_hand_mass(0.0);
  const int h = settings.derivative_half_width;
  if (h < 1) throw CalibrationError("calibration: derivative_half_width must be at least 1");
  const int n_all = static_cast<int>(samples.size()) - 2 * h;
  if (n_all < 201)
    throw CalibrationError("calibration: " + std::to_string(samples.size()) + " samples, need at least " +
                           std::to_string(201 + 2 * h) + " (a longer motion)");
  // Rigid-body torques at every interior sample.
  const std::vector<Vector6> qd_smooth = velocities_for_acceleration(samples, settings.qdd_filter_hz);
  Eigen::MatrixXd tau_rigid(n_all, 6), qdd_all(n_all, 6);
  for (int k = 0; k < n_all; ++k) {
    const CalibrationSample& s = samples[static_cast<std::size_t>(k + h)];
    const CalibrationSample& a = samples[static_cast<std::size_t>(k)];
    const CalibrationSample& b = samples[static_cast<std::size_t>(k + 2 * h)];
    const double span = b.t_s - a.t_s;
    if (!(span > 0.0)) throw CalibrationError("calibration: sample times must increase");
    const Vector6 qdd =
        (qd_smooth[static_cast<std::size_t>(k + 2 * h)] - qd_smooth[static_cast<std::size_t>(k)]) / span;
    Vector6 tau_hand = Vector6::Zero();
    if (!payload) {
      const Eigen::Matrix3d R_B_S = model.pose(model::Frame::Sensor, s.q).linear();
      const Vector6 d = s.w_S - offset_S;
      Vector6 w_load_B;
      w_load_B << R_B_S * d.head<3>(), R_B_S * d.tail<3>();
      tau_hand = model.jacobian(model::Frame::Sensor, s.q).transpose() * w_load_B;
    }
    qdd_all.row(k) = qdd.transpose();
    tau_rigid.row(k) = (arm.mass(s.q) * qdd + arm.coriolis(s.q, s.qd) + arm.gravity(s.q) - tau_hand).transpose();
  }
  // Row k of the fit is sample k + h + 1 (the first interior sample only opens the first period).
  const int n = n_all - 1;
  const bool mean = settings.current_is_period_mean;
  auto period = [&](const Eigen::MatrixXd& m) -> Eigen::MatrixXd {
    return mean ? Eigen::MatrixXd(0.5 * (m.topRows(n) + m.bottomRows(n))) : Eigen::MatrixXd(m.bottomRows(n));
  };
  tau_rigid = period(tau_rigid);
  qdd_all = period(qdd_all);

  const double dt_mean = (samples.back().t_s - samples.front().t_s) / static_cast<double>(samples.size() - 1);
  if (settings.signal_filter_hz > 0.0 && !(settings.signal_filter_hz < 0.5 / dt_mean))
    throw CalibrationError("calibration: the signal filter's corner must lie below half the sampling rate");
  // Filtered residuals are correlated over about 1 / (2 f_c): standard errors count independent samples.
  const double se_scale = settings.signal_filter_hz > 0.0
                              ? std::sqrt(std::max(1.0, 1.0 / (2.0 * settings.signal_filter_hz * dt_mean)))
                              : 1.0;
  JointFit fit;
  fit.samples = n;
  for (int j = 0; j < 6; ++j) {
    // I = (τ_rigid + L tanh(k q̇ / 2) + b q̇) / K: the measured current is the dependent variable, so its
    // noise does not bias the fit (as a regressor it would shrink K_τ by the noise-to-signal ratio²).
    // Unknowns x = (1/K, L/K, b/K).
    Eigen::MatrixX3d A(n, 3);
    Eigen::VectorXd y(n);
    for (int k = 0; k < n; ++k) {
      const CalibrationSample& s = samples[static_cast<std::size_t>(k + h + 1)];
      A(k, 0) = tau_rigid(k, j);
      A(k, 1) = std::tanh(0.5 * settings.friction_slope * s.qd[j]);
      A(k, 2) = s.qd[j];
      y[k] = s.current_A[j];
    }
    Eigen::VectorXd qdd_j = qdd_all.col(j);
    // Every column and the current through the same zero-phase low-pass: the equation is linear in its
    // columns, so it holds filtered as well, and what lies above the excitation's band (the soft hand's
    // own ringing on its wrist, the current's noise, a period's averaging of the current against the
    // sampled state) leaves both sides alike.
    if (settings.signal_filter_hz > 0.0) {
      auto filtered = [&](const Eigen::VectorXd& v) {
        const std::vector<double> f =
            filtfilt(std::vector<double>(v.data(), v.data() + v.size()), settings.signal_filter_hz, dt_mean);
        return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(f.data(), n));
      };
      for (int c = 0; c < 3; ++c) A.col(c) = filtered(A.col(c));
      y = filtered(y);
      qdd_j = filtered(qdd_j);
    }
    // Identifiability: the columns, scaled to unit length, must be far from collinear.
    Eigen::MatrixX3d An = A;
    for (int c = 0; c < 3; ++c) {
      const double norm = A.col(c).norm();
      if (!(norm > 0.0) || !(y.norm() > 0.0))
        throw CalibrationError("calibration: joint " + std::to_string(j + 1) + " did not move (or read no current)");
      An.col(c) /= norm;
    }
    const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::MatrixX3d>(An).singularValues();
    if (sv[2] < 1e-3 * sv[0])
      throw CalibrationError("calibration: joint " + std::to_string(j + 1) +
                             ": the motion does not separate K_tau, friction and viscous terms (condition " +
                             std::to_string(sv[0] / sv[2]) + "); swing it further and faster");
    // Friction cannot be negative: a negative estimate (noise on an almost frictionless joint) is fixed
    // at zero and the rest refitted.
    auto fit_with = [&](std::array<bool, 3> use, const Eigen::VectorXd& target) {
      Eigen::Vector3d x = solve_subset(A, target, use);
      for (int pass = 0; pass < 2 && (x[1] < 0.0 || x[2] < 0.0); ++pass) {
        if (x[1] < 0.0) use[1] = false;
        if (x[2] < 0.0) use[2] = false;
        x = solve_subset(A, target, use);
      }
      return x;
    };
    // With a rotor inertia J_r (the motor's, which no URDF holds, seen through the gearbox as J_r q̈_i),
    // its column joins the fit: K_τ's standard error is the four-column fit's, and the three-column
    // flow below fits what is left once J_r q̈ is taken out.
    Eigen::VectorXd y_arm = y;
    double rotor_over_k = 0.0, k_se_rotor = -1.0;
    if (settings.fit_rotor_inertia) {
      Eigen::MatrixXd A4(n, 4);
      A4 << A, qdd_j;
      const Eigen::Vector4d x4 = A4.colPivHouseholderQr().solve(y);
      const double s2 = (A4 * x4 - y).squaredNorm() / std::max(1, n - 4);
      const Eigen::Matrix4d c4 = s2 * (A4.transpose() * A4).inverse();
      rotor_over_k = x4[3];
      k_se_rotor = x4[0] > 0.0 ? se_scale * std::sqrt(std::max(0.0, c4(0, 0))) / x4[0] : INFINITY;
      y_arm = y - qdd_j * rotor_over_k;
    }
    Eigen::Vector3d x = fit_with({true, true, true}, y_arm);
    // Relative standard error of 1/K_τ (= that of K_τ to first order), from the residual variance.
    const double sigma2 = (A * x - y_arm).squaredNorm() / std::max(1, n - 3);
    const Eigen::Matrix3d cov = sigma2 * (A.transpose() * A).inverse();
    fit.k_tau_se[j] = x[0] > 0.0 ? se_scale * std::sqrt(std::max(0.0, cov(0, 0))) / x[0] : INFINITY;
    if (k_se_rotor >= 0.0) fit.k_tau_se[j] = std::max(fit.k_tau_se[j], k_se_rotor);
    fit.k_tau_fitted[static_cast<std::size_t>(j)] = x[0] > 0.0 && fit.k_tau_se[j] <= settings.max_k_tau_se;
    if (fit.k_tau_fitted[static_cast<std::size_t>(j)]) {
      fit.rotor_inertia[j] = rotor_over_k / x[0];
      y = y_arm;  // the residuals below are of the fit kept
    } else {
      const double k = settings.k_tau_nominal[j];
      if (!(k > 0.0))
        throw CalibrationError("calibration: joint " + std::to_string(j + 1) + ": nominal K_tau must be positive");
      const Eigen::VectorXd target = y - A.col(0) / k;
      x = fit_with({false, true, true}, target);
      x[0] = 1.0 / k;
    }
    const double k_tau = 1.0 / x[0];
    // Standard errors of L and b of the fit kept (x[1] = L/K, x[2] = b/K; K's own uncertainty aside).
    {
      const double s2 = (A * x - y).squaredNorm() / std::max(1, n - 3);
      const Eigen::Matrix3d c = s2 * (A.transpose() * A).inverse();
      fit.friction_L_se[j] = se_scale * k_tau * std::sqrt(std::max(0.0, c(1, 1)));
      fit.friction_viscous_se[j] = se_scale * k_tau * std::sqrt(std::max(0.0, c(2, 2)));
    }
    fit.k_tau[j] = k_tau;
    fit.friction_L[j] = std::max(0.0, x[1] * k_tau);
    fit.friction_viscous[j] = std::max(0.0, x[2] * k_tau);
    fit.residual_rms_Nm[j] = k_tau * std::sqrt((A * x - y).squaredNorm() / n);  // in torque units
    fit.torque_rms_Nm[j] = k_tau * std::sqrt(y.squaredNorm() / n);
  }
  return fit;
}

}  // namespace haptel::calib
