#include "bench/cycle_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <limits>
#include <memory>
#include <numbers>
#include <ostream>
#include <vector>

#include "log/machine.hpp"
#include "model/robot_model.hpp"
#include "stages/pipeline.hpp"
#include "stages/stage_config.hpp"

namespace haptel::bench {

using namespace stages;  // the stage types: Vector6, Isometry3d, ...

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The operator's hand at time t: a smooth path within ±8 cm and ±0.3 rad, clutch held, index bending.
haptel_hand_sample hand_at(double t) {
  haptel_hand_sample h{};
  h.struct_size = sizeof h;
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Vector3d(0.08 * std::sin(kTwoPi * 0.25 * t), 0.06 * std::sin(kTwoPi * 0.4 * t + 0.5),
                             0.05 * std::sin(kTwoPi * 0.3 * t));
  T.linear() = (Eigen::AngleAxisd(0.3 * std::sin(kTwoPi * 0.2 * t), Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.2 * std::sin(kTwoPi * 0.35 * t), Vector3d::UnitX()))
                   .toRotationMatrix();
  Eigen::Map<Eigen::Matrix4d>(h.T_L_H) = T.matrix();
  h.g_h = 0.5 * (1.0 + std::sin(kTwoPi * 0.1 * t)) * std::numbers::pi / 2;
  h.tracking_valid = 1;
  h.clutch = 1;
  h.t_ns = static_cast<int64_t>(t * 1e9);
  return h;
}

// What the robot reports (quasi-static: inertia not modelled): motors holding g(q) + F(q̇), the sensor carrying the hand
// and, every other second, a 10 N contact on it (so the haptic map and τ_e have work to do).
haptel_robot_state robot_state(const model::RobotModel& model, const Vector6& q, const Vector6& qd, double t) {
  haptel_robot_state s{};
  s.struct_size = sizeof s;
  s.n_joints = 6;
  s.t_ns = static_cast<int64_t>(t * 1e9);
  const Vector6 k_tau = (Vector6() << 13.2, 13.2, 13.2, 9.3, 9.3, 9.3).finished();
  const Isometry3d T_B_S = model.pose(model::Frame::Sensor, q);
  const Vector3d f_contact_B = (static_cast<int>(t) % 2 == 1) ? Vector3d(6.0, -8.0, 0.0) : Vector3d::Zero();
  Vector6 w_contact_B;
  w_contact_B << f_contact_B, Vector3d(0, 0, 0.08).cross(f_contact_B);
  // Motors hold gravity and friction (Eq. 12 with the paper's L) against the contact.
  Vector6 friction;
  const Vector6 L = (Vector6() << 7.8, 11.0, 8.0, 2.0, 2.0, 2.0).finished();
  for (int i = 0; i < 6; ++i) friction[i] = 2.0 * L[i] / (1.0 + std::exp(-50.0 * qd[i])) - L[i];
  const Vector6 tau = model.gravity(q) + friction - model.jacobian(model::Frame::Sensor, q).transpose() * w_contact_B;
  const Vector3d weight_S = T_B_S.linear().transpose() * (model.hand_mass_kg() * Vector3d(0, 0, -9.81));
  const Matrix3d Rt = T_B_S.linear().transpose();
  const Vector3d f_S = weight_S + Rt * w_contact_B.head<3>();
  const Vector3d n_S = model.hand_cog_S().cross(weight_S) + Rt * w_contact_B.tail<3>();
  for (int i = 0; i < 6; ++i) {
    s.q[i] = q[i];
    s.qd[i] = qd[i];
    s.current_A[i] = tau[i] / k_tau[i];
  }
  for (int i = 0; i < 3; ++i) {
    s.w_S[i] = f_S[i];
    s.w_S[3 + i] = n_S[i];
  }
  s.w_S_t_ns = s.t_ns;
  s.g_r_measured = std::numeric_limits<double>::quiet_NaN();
  return s;
}

CycleTiming summarise(std::vector<double>& us, std::uint64_t allocs, bool counted) {
  CycleTiming t;
  t.cycles = static_cast<int>(us.size());
  if (us.empty()) return t;
  std::sort(us.begin(), us.end());
  t.median_us = us[us.size() / 2];
  t.p99_us =
      us[std::min(us.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(us.size()))) - 1)];
  t.max_us = us.back();
  t.heap_allocs_per_cycle = counted ? static_cast<double>(allocs) / static_cast<double>(us.size()) : -1.0;
  return t;
}

// One run of the closed loop; `baseline` adds the paper's full LMA solve per cycle and follows it.
CycleTiming run(const BenchCycleOptions& o, const model::RobotModel& model, const config::Values& values, bool baseline,
                int& ik_failures, double& track_error, int& safety_stops) {
  const std::unique_ptr<Pipeline> pipeline = make_pipeline(values, model);
  const double kp = read_pipeline_config(values).ik.kp;
  KDL::ChainIkSolverPos_LMA lma(model.kdl_chain());
  KDL::JntArray q_seed(6), q_out(6);
  Vector6 q = (Vector6() << 0.3, -1.2, 1.5, -1.9, -1.57, 0.4).finished();
  Vector6 qd = Vector6::Zero();
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(o.cycles));
  std::uint64_t allocs = 0;
  CycleResult out;
  double error_sum = 0.0;
  pipeline->start(robot_state(model, q, qd, 0.0));
  const int total = o.warmup_cycles + o.cycles;
  for (int k = 0; k < total; ++k) {
    const double t = k * o.dt_s;
    const haptel_robot_state s = robot_state(model, q, qd, t);
    const haptel_hand_sample h = hand_at(t);
    Vector6 qd_cmd;

    const std::uint64_t a0 = o.heap_allocations ? o.heap_allocations() : 0;
    const auto t0 = Clock::now();
    out = pipeline->cycle(s, h, o.dt_s);
    if (out.stop) ++safety_stops;
    if (baseline) {
      // The paper's controller: solve the IK to T_B_D fully from the current q, then q̇ = K_p Δq.
      const Isometry3d& T_B_D = out.T_B_D;
      KDL::Frame target;
      for (int r = 0; r < 3; ++r) {
        target.p(r) = T_B_D.translation()[r];
        for (int c = 0; c < 3; ++c) target.M(r, c) = T_B_D.linear()(r, c);
      }
      for (int i = 0; i < 6; ++i) q_seed(i) = q[i];
      if (lma.CartToJnt(q_seed, target, q_out) < 0) ++ik_failures;
      for (int i = 0; i < 6; ++i) qd_cmd[i] = kp * (q_out(i) - q[i]);
    } else {
      for (int i = 0; i < 6; ++i) qd_cmd[i] = out.command.qd[i];
    }
    const auto t1 = Clock::now();
    const std::uint64_t a1 = o.heap_allocations ? o.heap_allocations() : 0;

    if (k >= o.warmup_cycles) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      allocs += a1 - a0;
      error_sum += (out.T_B_D.translation() - out.T_B_E.translation()).norm();
    }
    // A perfect velocity servo, with the UR5's joint speed limit applied to the baseline's command too.
    const double peak = qd_cmd.cwiseAbs().maxCoeff();
    if (peak > std::numbers::pi) qd_cmd *= std::numbers::pi / peak;
    qd = qd_cmd;
    q += qd * o.dt_s;
  }
  track_error = o.cycles > 0 ? error_sum / o.cycles : 0.0;
  return summarise(us, allocs, o.heap_allocations != nullptr);
}

void print_timing_json(const CycleTiming& t, std::ostream& out) {
  char buf[256];
  if (t.heap_allocs_per_cycle >= 0)
    std::snprintf(buf, sizeof buf,
                  "\"median_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f, \"heap_allocs_per_cycle\": %.4g",
                  t.median_us, t.p99_us, t.max_us, t.heap_allocs_per_cycle);
  else
    std::snprintf(buf, sizeof buf,
                  "\"median_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f, \"heap_allocs_per_cycle\": null",
                  t.median_us, t.p99_us, t.max_us);
  out << buf;
}

void print_timing_text(const char* name, const CycleTiming& t, std::ostream& out) {
  char buf[256];
  char allocs[32] = "not measured";
  if (t.heap_allocs_per_cycle >= 0) std::snprintf(allocs, sizeof allocs, "%.4g", t.heap_allocs_per_cycle);
  std::snprintf(buf, sizeof buf, "%-34s median_us %8.2f  p99_us %8.2f  max_us %8.2f  heap_allocs_per_cycle %s\n", name,
                t.median_us, t.p99_us, t.max_us, allocs);
  out << buf;
}

}  // namespace

BenchCycleResult run_bench_cycle(const BenchCycleOptions& o) {
  config::Values values = default_stage_values();
  values.set("estimation.estimator", "momentum_observer");  // the static estimate is computed as well
  const model::RobotModel model(model_spec_from_config(values, o.urdf_path));
  BenchCycleResult r;
  int unused = 0;
  r.haptel = run(o, model, values, false, unused, r.haptel_track_error_m, r.safety_stops);
  r.baseline = run(o, model, values, true, r.baseline_ik_failures, r.baseline_track_error_m, r.safety_stops);
  return r;
}

void print_bench_cycle(const BenchCycleResult& r, bool json, std::ostream& out) {
  char buf[256];
  if (json) {
    out << "{";
    print_timing_json(r.haptel, out);
    out << ", \"baseline\": {";
    print_timing_json(r.baseline, out);
    std::snprintf(buf, sizeof buf,
                  ", \"solver\": \"KDL ChainIkSolverPos_LMA\", \"ik_failures\": %d}, \"ratio_median\": %.2f, "
                  "\"ratio_p99\": %.2f, \"cycles\": %d, \"track_error_m\": %.5f, \"baseline_track_error_m\": %.5f, "
                  "\"safety_stops\": %d, \"machine\": ",
                  r.baseline_ik_failures, r.ratio_median(), r.ratio_p99(), r.haptel.cycles, r.haptel_track_error_m,
                  r.baseline_track_error_m, r.safety_stops);
    out << buf << "\"" << log::machine_text(log::this_machine()) << "\"}\n";
    return;
  }
  print_timing_text("haptel cycle (one DLS step):", r.haptel, out);
  print_timing_text("baseline (paper: KDL LMA solve):", r.baseline, out);
  std::snprintf(buf, sizeof buf,
                "ratio baseline/haptel: median %.1fx, p99 %.1fx   (%d cycles; LMA failures %d; mean |p_D - p_E| "
                "%.4f m vs %.4f m; safety stops %d)\n",
                r.ratio_median(), r.ratio_p99(), r.haptel.cycles, r.baseline_ik_failures, r.haptel_track_error_m,
                r.baseline_track_error_m, r.safety_stops);
  out << buf << "machine: " << log::machine_text(log::this_machine()) << "\n";
}

}  // namespace haptel::bench
