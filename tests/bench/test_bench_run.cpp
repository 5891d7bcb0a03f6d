// The contact benchmark end to end with the real Bullet plug-in (dlopen through the plug-in loader):
// the episode planner's invariants, a small benchmark whose counts must add up, and shard + merge giving
// exactly the single run's result. Accuracy is the benchmark's business, not this test's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bench/contact_bench.hpp"
#include "bench/contact_sweep.hpp"
#include "bench/episode_plan.hpp"
#include "haptel/scene/scene.hpp"
#include "model/robot_model.hpp"
#include "truth/contact_world.hpp"
#include "truth/geometry_sources.hpp"

using namespace haptel::bench;
namespace fs = std::filesystem;

namespace {

ContactBenchOptions small_options(int n) {
  ContactBenchOptions o;
  o.n = n;
  o.seed = 11;
  o.urdf_path = HAPTEL_UR5_URDF;
  o.plugin_path = {HAPTEL_PLUGIN_DIR};
  o.threads = 2;
  return o;
}

// metrics.json without wall_s (the one figure a merge cannot reproduce).
std::string metrics_without_wall(const ContactBenchRun& run) {
  std::string m = metrics_json(run);
  const auto at = m.find("\"wall_s\"");
  const auto end = m.find('\n', at);
  return m.erase(at, end - at);
}

haptel::model::RobotModel make_model() {
  haptel::model::ModelSpec spec;
  spec.urdf_path = HAPTEL_UR5_URDF;
  return haptel::model::RobotModel(spec);
}

// The planner on the UR5 and the default table, with the default settings.
struct PlannerSetup {
  haptel::model::RobotModel model = make_model();
  std::vector<haptel::truth::RobotShape> shapes =
      haptel::truth::robot_shapes_from_urdf(HAPTEL_UR5_URDF, model.link_names());
  haptel::truth::SceneShape table = haptel::truth::scene_shapes_from_file("").front();
  PlannerSettings settings;
  EpisodePlanner planner{model, shapes, table, settings};
};

}  // namespace

TEST(EpisodePlanner, PlansAreDeterministicAndWithinTheIssuesRanges) {
  const PlannerSetup ps;
  const auto& [model, shapes, table, settings, planner] = ps;
  EpisodePlanner again(model, shapes, table, settings);
  int kinds[3] = {0, 0, 0};
  int stops = 0, forces = 0;
  for (int i = 0; i < 30; ++i) {
    const EpisodePlan p = planner.plan(5, i);
    EXPECT_EQ(scene_yaml(p, table), scene_yaml(again.plan(5, i), table)) << "episode " << i;
    ++kinds[static_cast<int>(p.kind)];
    stops += static_cast<int>(p.stop_times.size());
    // End-effector speed along the plan, by finite differences of the model's FK: at most 0.5 m/s (a
    // little slack for the finite difference).
    double v_max = 0;
    for (double t = 0; t < p.duration_s; t += 0.004) {
      const Eigen::Vector3d a = model.pose(haptel::model::Frame::Tip, p.position(t)).translation();
      const Eigen::Vector3d b = model.pose(haptel::model::Frame::Tip, p.position(t + 0.004)).translation();
      v_max = std::max(v_max, (b - a).norm() / 0.004);
    }
    EXPECT_LE(v_max, settings.ee_speed_max * 1.02) << "episode " << i;
    // The plan's velocity is the derivative of its position.
    for (const auto& m : p.moves) {
      const double t = m.t0 + 0.37 * m.duration;
      const Vector6 fd = (p.position(t + 1e-5) - p.position(t - 1e-5)) / 2e-5;
      EXPECT_LT((fd - p.velocity(t)).norm(), 1e-4) << "episode " << i;
    }
    for (const auto& f : p.forces) {
      ++forces;
      EXPECT_GE(f.f_B.norm(), settings.force_min_N - 1e-9);
      EXPECT_LE(f.f_B.norm(), settings.force_max_N + 1e-9);
      EXPECT_GE(f.start_s, p.warmup_s);
      EXPECT_LE(f.end_s, p.duration_s);
      EXPECT_GE(f.end_s - f.start_s, settings.force_duration_min_s - 1e-9);
    }
    // The scene file is one the scene reader accepts, with the plan's forces and obstacles.
    const auto scene = haptel::scene::parse_scene(scene_yaml(p, table), "episode.yaml");
    EXPECT_EQ(scene.forces.size(), p.forces.size());
    EXPECT_EQ(scene.objects.size(), p.obstacles.size());
    for (std::size_t k = 0; k < p.obstacles.size(); ++k) {
      EXPECT_TRUE(scene.objects[k].is_static);
      EXPECT_LT((scene.objects[k].T_B_O.translation() - p.obstacles[k].T_B_O.translation()).norm(), 1e-12);
      EXPECT_LT((scene.objects[k].T_B_O.linear() - p.obstacles[k].T_B_O.linear()).norm(), 1e-9);
    }
    ASSERT_TRUE(scene.q0.has_value());
    for (int j = 0; j < 6; ++j) EXPECT_EQ((*scene.q0)[static_cast<std::size_t>(j)], p.q0[j]);
  }
  EXPECT_GT(kinds[0], 0);
  EXPECT_GT(kinds[1], 0);
  EXPECT_GT(kinds[2], 0);
  EXPECT_GT(stops, 0);
  EXPECT_GT(forces, 0);
}

// An obstacle stands in the scene from the first cycle, so nothing but its approach may come near it:
// the start pose (where the sensor's bias is taken) and any motion before the approach stay clear.
// Measured against the planner's own geometry (the URDF's collision shapes) with FCL.
TEST(EpisodePlanner, AnObstacleIsReachedOnlyByItsApproach) {
  const PlannerSetup ps;
  const auto& [model, shapes, table, settings, planner] = ps;
  const int n_links = static_cast<int>(model.link_names().size());
  int checked = 0;
  std::vector<Eigen::Isometry3d> T_B_L;
  std::vector<haptel::truth::LinkContacts> out;
  // Episodes 540-699 of seed 1 hold two whose start pose the planner once put inside the box.
  for (int i = 540; i < 700; ++i) {
    const EpisodePlan p = planner.plan(1, i);
    if (p.kind != EpisodeKind::Obstacle) continue;
    ASSERT_EQ(p.obstacles.size(), 1u);
    haptel::truth::SceneShape box;
    box.name = "obstacle";
    box.primitive = {haptel::truth::Primitive::Box, p.obstacles[0].size};
    box.T_B_O = p.obstacles[0].T_B_O;
    haptel::truth::ContactWorld world(shapes, {box}, n_links, haptel::truth::WorldOptions{});
    auto distance = [&](const Vector6& q) {
      model.link_poses(q, T_B_L);
      world.query(T_B_L, out);
      double d = 1e9;
      for (const auto& l : out) d = std::min(d, l.min_distance);
      return d;
    };
    double first_near = -1.0;
    for (double t = 0.0; t <= p.duration_s && first_near < 0.0; t += 0.5 * settings.period_s)
      if (distance(p.position(t)) < 0.5 * settings.clearance_m) first_near = t;
    ASSERT_GT(first_near, 0.0) << "episode " << i << ": the start pose is within reach of the obstacle";
    // The move under way when the arm first comes near the box is the one that presses into it.
    const Move* approach = nullptr;
    for (const auto& m : p.moves)
      if (first_near >= m.t0 && first_near <= m.end()) approach = &m;
    ASSERT_NE(approach, nullptr) << "episode " << i << ": near the obstacle while holding still";
    EXPECT_LT(distance(approach->qb), 0.0) << "episode " << i << ": a move other than the approach reaches the box";
    ++checked;
  }
  EXPECT_GT(checked, 20);
  // Another draw for the same index is another plan, and deterministic.
  EXPECT_NE(scene_yaml(planner.plan(1, 3, 1), table), scene_yaml(planner.plan(1, 3), table));
  EXPECT_EQ(scene_yaml(planner.plan(1, 3, 1), table), scene_yaml(planner.plan(1, 3, 1), table));
}

TEST(ContactBench, SmallRunCountsAddUp) {
  const ContactBenchRun run = run_contact_bench(small_options(24));
  ASSERT_EQ(run.episodes.size(), 24u);
  ASSERT_EQ(run.estimators.size(), estimator_names().size());
  int64_t events = 0;
  for (const auto& ep : run.episodes) {
    EXPECT_GT(ep.cycles_scored, 0);
    EXPECT_LE(ep.cycles_scored, ep.cycles);
    events += static_cast<int64_t>(ep.events.size());
    for (const auto& c : ep.estimators) {
      int64_t confusion = 0;
      for (const auto& row : c.confusion)
        for (auto x : row) confusion += x;
      EXPECT_EQ(confusion, ep.cycles_scored) << "episode " << ep.index;
      EXPECT_EQ(c.arm.tp + c.arm.fp + c.arm.fn + c.arm.tn, ep.cycles_scored);
      EXPECT_EQ(c.hand.tp + c.hand.fp + c.hand.fn + c.hand.tn, ep.cycles_scored);
      // Truly active cycles per channel, counted two ways.
      int64_t arm_true = 0, hand_true = 0;
      for (int e = 0; e < kClasses; ++e) {
        arm_true += c.confusion[1][static_cast<std::size_t>(e)] + c.confusion[3][static_cast<std::size_t>(e)];
        hand_true += c.confusion[2][static_cast<std::size_t>(e)] + c.confusion[3][static_cast<std::size_t>(e)];
      }
      EXPECT_EQ(arm_true, c.arm.tp + c.arm.fn);
      EXPECT_EQ(hand_true, c.hand.tp + c.hand.fn);
      EXPECT_EQ(c.arm.force_n, arm_true);
      EXPECT_EQ(static_cast<int64_t>(c.outcomes.size()), static_cast<int64_t>(ep.events.size()));
      EXPECT_EQ(c.arm.events + c.hand.events, static_cast<int64_t>(ep.events.size()));
      EXPECT_LE(c.free_cycles_no_stop, c.free_cycles);
      EXPECT_LE(c.free_cycles, ep.cycles_scored);
      int64_t noise = 0;
      for (auto x : c.noise_arm) noise += x;
      EXPECT_EQ(noise, c.free_cycles);
      // Hidden cycles are truly active arm cycles; a hidden event is an arm event.
      EXPECT_LE(c.hidden_arm_correct, c.hidden_arm_cycles);
      EXPECT_LE(c.hidden_arm_cycles, arm_true);
      for (std::size_t i = 0; i < ep.events.size(); ++i) {
        if (ep.events[i].channel == 2) {
          EXPECT_EQ(c.outcomes[i].visible_ms, 0.0f);
        }
      }
    }
  }
  EXPECT_GT(events, 0);  // 24 episodes hold contacts
  // Direction ceiling: counted over the truly active cycles only; where every contact is a scripted
  // force, the simulation reports the force's own direction as the normal, so the true force must call
  // for the normal's motor in every cycle (a sign or frame slip between the two would not).
  int64_t ceiling_n = 0, scripted_n = 0;
  for (const auto& ep : run.episodes) {
    const auto& dc = ep.direction_ceiling;
    const EstimatorCounts& c = ep.estimators.front();
    EXPECT_LE(dc.arm_ok, dc.arm_n);
    EXPECT_LE(dc.hand_ok, dc.hand_n);
    EXPECT_LE(dc.arm_n, c.arm.tp + c.arm.fn);
    EXPECT_LE(dc.hand_n, c.hand.tp + c.hand.fn);
    ceiling_n += dc.arm_n + dc.hand_n;
    if (ep.kind == "scripted") {
      EXPECT_EQ(dc.arm_ok, dc.arm_n) << "episode " << ep.index;
      EXPECT_EQ(dc.hand_ok, dc.hand_n) << "episode " << ep.index;
      scripted_n += dc.arm_n + dc.hand_n;
    }
  }
  EXPECT_GT(ceiling_n, 0);
  EXPECT_GT(scripted_n, 0);
  for (std::size_t e = 0; e < run.estimators.size(); ++e) {
    const EstimatorMetrics m = compute_metrics(run.episodes, e, run.scoring);
    int64_t total = 0;
    for (const auto& row : m.confusion)
      for (auto x : row) total += x;
    int64_t scored = 0;
    for (const auto& ep : run.episodes) scored += ep.cycles_scored;
    EXPECT_EQ(total, scored);
    EXPECT_EQ(m.cycles, scored);
    EXPECT_GE(m.channel_accuracy, 0.0);
    EXPECT_LE(m.channel_accuracy, 1.0);
    EXPECT_EQ(m.events, events);
    EXPECT_LE(m.missed_10N_hidden, m.missed_10N);
    // Hidden events can still be detected (by noise); the undetected ones are among them.
    EXPECT_LE(m.missed_10N_hidden, m.events_10N - m.events_10N_observable);
    EXPECT_LE(m.slow_arm_events_visible_at_onset, m.slow_arm_events);
    EXPECT_LE(m.slow_arm_events, m.slow_events);
    // Isolation gates only the momentum observers' arm channel (contact_point); the Eq. 13 maps render
    // whatever τ_k is, so nothing is hidden from the static estimators.
    EXPECT_EQ(m.isolation_gated, run.estimators[e].rfind("momentum_observer", 0) == 0) << run.estimators[e];
    if (!m.isolation_gated) {
      EXPECT_EQ(m.hidden_arm_cycles, 0);
    }
  }
  // The output files, with the issue's keys.
  const fs::path dir = fs::temp_directory_path() / "haptel_test_bench_small";
  fs::remove_all(dir);
  write_bench_outputs(run, dir.string());
  for (const char* f : {"metrics.json", "details.json", "metrics.md", "events.csv", "raw.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  {
    std::ifstream md(dir / "metrics.md"), details(dir / "details.json");
    std::stringstream m, d;
    m << md.rdbuf();
    d << details.rdbuf();
    EXPECT_NE(m.str().find("Targets (momentum observer):"), std::string::npos);
    EXPECT_NE(d.str().find("\"targets_momentum_observer\""), std::string::npos);
  }
  std::ifstream in(dir / "metrics.json");
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* key : {"\"episodes\"",
                          "\"seed\"",
                          "\"wall_s\"",
                          "\"static_paper_literal\"",
                          "\"static\"",
                          "\"momentum_observer\"",
                          "\"channel_accuracy\"",
                          "\"precision_arm\"",
                          "\"recall_arm\"",
                          "\"precision_hand\"",
                          "\"recall_hand\"",
                          "\"recall_10N\"",
                          "\"false_alarms_per_min\"",
                          "\"false_alarms_per_min_stops\"",
                          "\"latency_p50_ms\"",
                          "\"latency_p95_ms\"",
                          "\"isolation_accuracy\"",
                          "\"force_rmse_arm_N\"",
                          "\"force_rmse_hand_N\"",
                          "\"direction_accuracy\"",
                          "\"direction_accuracy_force\"",
                          "\"direction_accuracy_force_arm\"",
                          "\"direction_accuracy_force_hand\"",
                          "\"confusion\""})
    EXPECT_NE(ss.str().find(key), std::string::npos) << key;
  // events.csv: a header and one line per event, three columns per estimator after the event's ten.
  std::ifstream csv(dir / "events.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) {
    if (lines == 0) {
      EXPECT_NE(line.find(",momentum_observer_torque_visible_ms"), std::string::npos) << line;
    }
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 9 + 3 * static_cast<std::ptrdiff_t>(run.estimators.size()))
        << line;
    ++lines;
  }
  EXPECT_EQ(lines, 1 + events);
  fs::remove_all(dir);
}

TEST(ContactBench, ShardsMergeToTheSingleRun) {
  auto one = small_options(9);
  one.estimators = {"static", "momentum_observer"};
  const ContactBenchRun single = run_contact_bench(one);
  std::vector<ContactBenchRun> shards;
  const fs::path base = fs::temp_directory_path() / "haptel_test_bench_shards";
  fs::remove_all(base);
  for (int k = 1; k <= 3; ++k) {
    auto o = one;
    o.shard_k = k;
    o.shard_n = 3;
    o.threads = 1;
    const ContactBenchRun part = run_contact_bench(o);
    EXPECT_EQ(part.episodes.size(), 3u);
    for (const auto& ep : part.episodes) EXPECT_EQ(ep.index % 3, k - 1);
    // Through the files, as `haptel bench merge` does.
    const std::string dir = (base / ("shard" + std::to_string(k))).string();
    write_bench_outputs(part, dir);
    shards.push_back(load_bench_run(dir));
  }
  std::swap(shards[0], shards[2]);  // the order of the shards must not matter
  const ContactBenchRun merged = merge_bench_runs(shards);
  EXPECT_EQ(metrics_without_wall(merged), metrics_without_wall(single));
  EXPECT_EQ(events_csv(merged), events_csv(single));
  auto strip = [](std::string d) {
    for (const char* key : {"\"wall_s\"", "\"shards\""}) {
      const auto at = d.find(key);
      d.erase(at, d.find('\n', at) - at);
    }
    const auto wall_target = d.find("\"metric\": \"wall_s\"");  // its figure and the shards it names
    if (wall_target != std::string::npos) d.erase(wall_target, d.find('}', wall_target) - wall_target);
    return d;
  };
  EXPECT_EQ(strip(details_json(merged)), strip(details_json(single)));
  EXPECT_THROW(merge_bench_runs({shards[0], shards[0]}), BenchError);
  fs::remove_all(base);
}

// A sweep's point is the plain run with that value: the same episodes, the same figures (wall time aside),
// whether the key is a pipeline key or a backend parameter; and the files a user reads are there.
TEST(ContactBench, SweepPointEqualsThePlainRunWithThatValue) {
  auto base = small_options(4);
  base.estimators = {"momentum_observer"};
  base.calibration = "nominal";
  const SweepSpec spec = parse_sweep("haptic_map.threshold=4,8");
  ASSERT_EQ(spec.values, (std::vector<std::string>{"4", "8"}));
  const std::vector<SweepPoint> points = run_contact_sweep(base, spec, nullptr);
  ASSERT_EQ(points.size(), 2u);
  auto plain = base;
  plain.estimator_overrides = {{"haptic_map.threshold", "8"}};
  const ContactBenchRun single = run_contact_bench(plain);
  EXPECT_EQ(metrics_without_wall(points[1].run), metrics_without_wall(single));
  EXPECT_EQ(events_csv(points[1].run), events_csv(single));
  // The two values differ where the threshold matters: a higher one never detects more.
  EXPECT_NE(metrics_without_wall(points[0].run), metrics_without_wall(points[1].run));

  const SweepSpec backend = parse_sweep("backend.mismatch=0.1");
  const auto bp = sweep_point_options(base, backend, "0.1");
  ASSERT_EQ(bp.backend_params.size(), 1u);
  EXPECT_EQ(bp.backend_params[0], (std::pair<std::string, std::string>{"mismatch", "0.1"}));
  const auto lists = parse_sweep("estimation.isolation_threshold=1,1,1,0.3,0.3,0.3;2,2,2,0.5,0.5,0.5");
  ASSERT_EQ(lists.values.size(), 2u);
  EXPECT_EQ(lists.values[1], "2,2,2,0.5,0.5,0.5");
  EXPECT_THROW(parse_sweep("haptic_map.threshold"), BenchError);
  EXPECT_THROW(parse_sweep("haptic_map.threshold=4,4"), BenchError);

  const fs::path dir = fs::temp_directory_path() / "haptel_test_bench_sweep";
  fs::remove_all(dir);
  write_sweep_outputs(spec, points, dir.string());
  std::ifstream csv(dir / "sweep.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 3u);  // a header and one row per value
  EXPECT_EQ(lines[0].rfind("haptic_map.threshold,estimator,channel_accuracy,recall_10N,", 0), 0u) << lines[0];
  EXPECT_EQ(lines[2].rfind("8,momentum_observer,", 0), 0u) << lines[2];
  for (const char* f : {"sweep_roc.svg", "sweep_roc.png", "value_1/metrics.json", "value_2/metrics.json"})
    EXPECT_GT(fs::file_size(dir / f), 0u) << f;
  fs::remove_all(dir);
}

TEST(ContactBench, RefusesBadOptions) {
  auto o = small_options(2);
  o.estimators = {"kalman"};
  EXPECT_THROW(run_contact_bench(o), BenchError);
  o = small_options(2);
  o.backend = "no_such_backend";
  EXPECT_THROW(run_contact_bench(o), BenchError);
  o = small_options(2);
  o.backend_params = {{"no_such_param", "1"}};
  EXPECT_THROW(run_contact_bench(o), BenchError);
  o = small_options(0);
  EXPECT_THROW(run_contact_bench(o), BenchError);
}

// A robot whose motors miss the nominal K_tau by 30 % (signs +,-,+,-,+,-) and whose hand weighs 30 % more
// than the URDF's: the dynamic identification (a Fourier excitation, the rigid-body dynamics with the
// payload the sensor weighed, a rotor inertia per joint) must find joints 1-5 within 2 % of the simulated
// K_tau, report every joint's standard error, and say which joint it could not identify (the last wrist
// joint: a few g·m² of inertia, no gravity torque to see), and weigh the hand.
TEST(ContactBench, DynamicCalibrationIdentifiesTheJointsAtThirtyPerCentMismatch) {
  auto o = small_options(1);
  o.estimators = {"momentum_observer"};
  o.calibration = "dynamic";
  o.backend_params = {{"mismatch", "0.3"}};
  const ContactBenchRun run = run_contact_bench(o);
  ASSERT_EQ(run.calibration.size(), 5u);
  EXPECT_EQ(run.calibration_source.rfind("dynamic", 0), 0u) << run.calibration_source;
  EXPECT_NE(run.calibration_source.find("K_tau relative standard error"), std::string::npos) << run.calibration_source;
  auto list = [&](const std::string& key) {
    std::vector<double> xs;
    for (const auto& [k, v] : run.calibration)
      if (k == key) {
        std::stringstream in(v);
        for (std::string item; std::getline(in, item, ',');) xs.push_back(std::stod(item));
      }
    return xs;
  };
  const auto k_tau = list("estimation.k_tau");
  ASSERT_EQ(k_tau.size(), 6u);
  const double nominal[6] = {13.2, 13.2, 13.2, 9.3, 9.3, 9.3};
  for (int j = 0; j < 5; ++j) {
    const double truth = nominal[j] * (j % 2 == 0 ? 1.3 : 0.7);
    EXPECT_NEAR(k_tau[static_cast<std::size_t>(j)], truth, 0.02 * truth) << "joint " << j + 1;
  }
  EXPECT_NE(run.calibration_source.find("joint(s) 6 kept nominal"), std::string::npos) << run.calibration_source;
  // The simulated hand: the URDF's 0.5 kg with the mismatch, its CoG 2, -2, 4 mm off the URDF's (0, 0,
  // 60 mm). Tolerances: 2 % and 3 mm, what the soft wrist's sag under the hand's weight (m g c_z / k ≈
  // 0.02 rad, 1.3 mm at the CoG) and the motion's unmodelled inertial loads leave.
  const auto mass = list("robot.hand_mass"), cog = list("robot.hand_cog");
  ASSERT_EQ(mass.size(), 1u);
  ASSERT_EQ(cog.size(), 3u);
  EXPECT_NEAR(mass[0], 0.5 * 1.3, 0.02 * 0.65);
  EXPECT_NEAR(cog[0], 0.002, 0.003);
  EXPECT_NEAR(cog[1], -0.002, 0.003);
  EXPECT_NEAR(cog[2], 0.064, 0.003);
}

TEST(ContactBench, AutoCalibrationFindsTheSimulatedRobotsTorqueConstantsAndFriction) {
  // The backend's default "true" robot misses the nominal values by 3 %, signs +,-,+,-,+,- per joint;
  // calibrated on that robot, joints 2 and 3 (the ones carrying the arm's weight) must come out within
  // 0.5 % of the simulated K_tau and L, which the nominal values miss by 3 %.
  auto o = small_options(1);
  o.estimators = {"momentum_observer"};
  o.estimator_overrides = {{"haptic_map.threshold", "6"}};
  const ContactBenchRun run = run_contact_bench(o);
  ASSERT_EQ(run.calibration.size(), 3u);
  EXPECT_EQ(run.calibration_source.rfind("auto", 0), 0u) << run.calibration_source;
  auto list = [&](const std::string& key) {
    for (const auto& [k, v] : run.calibration)
      if (k == key) {
        std::vector<double> xs;
        std::stringstream in(v);
        for (std::string item; std::getline(in, item, ',');) xs.push_back(std::stod(item));
        return xs;
      }
    ADD_FAILURE() << key << " missing";
    return std::vector<double>(6, 0.0);
  };
  const auto k_tau = list("estimation.k_tau");
  const auto L = list("estimation.friction_L");
  const auto b = list("estimation.friction_viscous");
  EXPECT_NEAR(k_tau[1], 13.2 * 0.97, 0.005 * 13.2);
  EXPECT_NEAR(k_tau[2], 13.2 * 1.03, 0.005 * 13.2);
  EXPECT_NEAR(L[1], 11.0 * 0.97, 0.005 * 11.0);
  EXPECT_NEAR(L[2], 8.0 * 1.03, 0.01 * 8.0);
  // The viscous friction the paper's Eq. 12 leaves out (backend default 0.8 N·m·s/rad on joints 1-3)
  // is found too (the simulation's own joint losses add to it, hence the one-sided bound).
  EXPECT_GT(b[0], 0.7);
  EXPECT_GT(b[2], 0.5);
  // The override reached the pipelines (it is part of the run's settings, so shards must agree on it).
  EXPECT_NE(run.settings.find("haptic_map.threshold=6"), std::string::npos);

  o.calibration = "nominal";
  EXPECT_TRUE(run_contact_bench(o).calibration.empty());
  o.calibration = "/no/such/calibration.yaml";
  EXPECT_THROW(run_contact_bench(o), BenchError);
  o.calibration = "auto";
  o.estimator_overrides = {{"estimation.no_such_key", "1"}};
  EXPECT_THROW(run_contact_bench(o), BenchError);
}
