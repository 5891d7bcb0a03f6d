// The ground truth on its own thread (loop/truth_worker): every job's gt_* columns and true-force
// maxima equal those of a second GroundTruth updated directly with the same inputs, whether the worker
// ran the job or collect() took it back; the target's moves reach the worker; misuse is refused; a
// worker destroyed with a job posted stops.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <thread>

#include "log/log_row.hpp"
#include "loop/truth_worker.hpp"
#include "model/robot_model.hpp"

using haptel::loop::TruthWorker;
using haptel::truth::GroundTruth;
using Vector6 = Eigen::Matrix<double, 6, 1>;
namespace col = haptel::log::col;

namespace {

haptel::model::RobotModel make_model() {
  haptel::model::ModelSpec spec;
  spec.urdf_path = HAPTEL_UR5_URDF;
  return haptel::model::RobotModel(spec);
}

std::string scene(const char* name) { return std::string(HAPTEL_ASSET_DIR) + "/scenes/" + name; }

haptel_true_contact sim_contact(const std::string& link, const Eigen::Vector3d& p_B, const Eigen::Vector3d& f_B) {
  haptel_true_contact c{};
  c.struct_size = sizeof(c);
  std::strncpy(c.link, link.c_str(), sizeof(c.link) - 1);
  std::strncpy(c.other, "scripted", sizeof(c.other) - 1);
  const Eigen::Vector3d n_B = f_B.normalized();
  for (int i = 0; i < 3; ++i) {
    c.p_B[i] = p_B[i];
    c.n_B[i] = n_B[i];
    c.f_B[i] = f_B[i];
  }
  return c;
}

// NaN-aware equality of the ground truth's columns (gt_arm .. gt_dist).
void expect_same_truth_columns(const haptel::log::LogRow& got, const haptel::log::LogRow& want,
                               const std::string& where) {
  for (int c = col::gt_arm; c <= col::gt_dist; ++c) {
    if (std::isnan(want[c])) {
      EXPECT_TRUE(std::isnan(got[c])) << where << " column " << c;
    } else {
      EXPECT_EQ(got[c], want[c]) << where << " column " << c;
    }
  }
}

enum class Path { Worker, TakenBack };

class TruthWorkerPaths : public ::testing::TestWithParam<Path> {};

TEST_P(TruthWorkerPaths, SameResultsAsTheGroundTruthComputedDirectly) {
  const auto model = make_model();
  const auto values = haptel::truth::default_truth_values();
  GroundTruth threaded(model, HAPTEL_UR5_URDF, scene("hard_target_b.yaml"), values);
  GroundTruth direct(model, HAPTEL_UR5_URDF, scene("hard_target_b.yaml"), values);
  threaded.set_forces_known(true);
  direct.set_forces_known(true);
  TruthWorker worker(threaded, 8);

  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> around(-1.0, 1.0);
  const Vector6 q0 = (Vector6() << 0, -1.5708, 1.5708, 0, 1.5708, -1.5708).finished();  // the scenes' start pose
  const auto& links = model.link_names();
  int in_contact = 0, with_force = 0;
  for (int n = 0; n < 300; ++n) {
    Vector6 q = q0;
    for (int j = 0; j < 6; ++j) q[j] += (j < 3 ? 0.8 : 1.5) * around(rng);
    std::vector<haptel_true_contact> contacts;
    if (n % 3 == 0)  // a force on a random link, as the simulation reports one
      contacts.push_back(sim_contact(links[1 + static_cast<std::size_t>(n / 3) % (links.size() - 1)],
                                     Eigen::Vector3d(0.3, 0.1, 0.4),
                                     Eigen::Vector3d(around(rng), around(rng), 1.0) * 20.0));
    // The target moves every 50 jobs (a carried ball); the worker must apply it before the job's query.
    const Eigen::Vector3d target_p_B = n % 50 == 49
                                           ? Eigen::Vector3d(0.45 + 0.001 * n, 0.1, 0.2)
                                           : Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

    haptel::log::LogRow got, want;
    got.clear();
    want.clear();
    if (GetParam() == Path::TakenBack) {
      // Posted and collected at once: the worker rarely claims it first; the results must not depend on it.
      worker.post(q, contacts, target_p_B, got);
    } else {
      worker.post(q, contacts, target_p_B, got);
      std::this_thread::sleep_for(std::chrono::microseconds(300));  // the worker has long claimed it
    }
    const TruthWorker::Maxima m = worker.collect();

    if (target_p_B.allFinite()) direct.set_target_position(target_p_B);
    direct.update(q, contacts, want);
    const std::string where = "job " + std::to_string(n);
    expect_same_truth_columns(got, want, where);
    EXPECT_EQ(m.f_w_norm, direct.sample().f_hand_B.norm()) << where;
    EXPECT_EQ(m.tau_k_norm, haptel::truth::true_arm_torque(direct, contacts).norm()) << where;
    in_contact += want[col::gt_arm] > 0 || want[col::gt_hand] > 0;
    with_force += m.tau_k_norm > 0 || m.f_w_norm > 0;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_GT(in_contact, 30) << "the draw must exercise contacts";
  EXPECT_GT(with_force, 30) << "and true forces";
  // Each regime exercised the path it is named after at least once (how often depends on the machine).
  if (GetParam() == Path::Worker) {
    EXPECT_LT(worker.taken_back(), 300u) << "the worker ran jobs";
  } else {
    EXPECT_GT(worker.taken_back(), 0u) << "collect() took jobs back";
  }
  EXPECT_EQ(worker.collect().f_w_norm, 0.0) << "nothing posted: nothing to collect";
}

INSTANTIATE_TEST_SUITE_P(BothPaths, TruthWorkerPaths, ::testing::Values(Path::Worker, Path::TakenBack),
                         [](const ::testing::TestParamInfo<Path>& p) {
                           return std::string(p.param == Path::Worker ? "RunByTheWorker" : "TakenBackByCollect");
                         });

TEST(TruthWorker, RefusesASecondJobAndMoreContactsThanItHasRoomFor) {
  const auto model = make_model();
  GroundTruth truth(model, HAPTEL_UR5_URDF, "", haptel::truth::default_truth_values());
  TruthWorker worker(truth, 2);
  haptel::log::LogRow row;
  row.clear();
  const Vector6 q = Vector6::Zero();
  const Eigen::Vector3d no_target = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<haptel_true_contact> three(
      3, sim_contact("forearm_link", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()));
  EXPECT_THROW(worker.post(q, three, no_target, row), std::length_error);
  worker.post(q, {}, no_target, row);
  EXPECT_THROW(worker.post(q, {}, no_target, row), std::logic_error);
  worker.collect();
  EXPECT_FALSE(std::isnan(row[col::gt_dist])) << "the job ran";
}

TEST(TruthWorker, DestroyedWithAJobPostedOrRunningItStops) {
  // The loop may be left by an exception with a job posted, or the worker still computing one; the
  // destructor must stop the thread in either case (a kDone stored over the quit request would hang it).
  const auto model = make_model();
  GroundTruth truth(model, HAPTEL_UR5_URDF, scene("soft_target_a.yaml"), haptel::truth::default_truth_values());
  haptel::log::LogRow row;
  row.clear();
  const Vector6 q = (Vector6() << 0, -1.5708, 1.5708, 0, 1.5708, -1.5708).finished();
  const Eigen::Vector3d no_target = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < 300; ++k) {
    TruthWorker short_lived(truth, 2);
    short_lived.post(q, {}, no_target, row);
    // 0 to 30 us: before, during and after the worker's ~10 us query.
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(k % 31);
    while (std::chrono::steady_clock::now() < until) {
    }
  }
}

}  // namespace
