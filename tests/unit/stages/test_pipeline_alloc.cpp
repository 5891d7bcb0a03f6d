// Pipeline::cycle must not touch the heap once running, with either estimator and through every branch
// (engaged, holding, contact, safety stop). This binary counts its heap allocations
// (tests/support/alloc_counter.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"

#include "stage_test_util.hpp"
#include "stages/pipeline.hpp"
#include "stages/stage_config.hpp"

using namespace stage_test;
using namespace haptel::stages;

namespace {

haptel_robot_state state_at(const haptel::model::RobotModel& model, const Vector6& q, double push_N) {
  haptel_robot_state s{};
  s.struct_size = sizeof s;
  s.n_joints = 6;
  const Vector6 g = model.gravity(q);
  const Vector6 k = v6(13.2, 13.2, 13.2, 9.3, 9.3, 9.3);
  for (int i = 0; i < 6; ++i) {
    s.q[i] = q[i];
    s.qd[i] = 0.2;
    s.current_A[i] = g[i] / k[i];
  }
  s.w_S[0] = push_N;
  s.w_S[2] = -4.9;
  s.g_r_measured = NAN;
  return s;
}

void expect_no_allocations(const char* estimator) {
  const haptel::model::RobotModel model(ur5_spec());
  auto values = default_stage_values();
  values.set("estimation.estimator", estimator);
  const auto dut_owner = make_pipeline(values, model);
  Pipeline& dut = *dut_owner;
  Vector6 q = ur5_working_posture();
  haptel_hand_sample h{};
  h.struct_size = sizeof h;
  for (int i = 0; i < 4; ++i) h.T_L_H[i * 5] = 1.0;
  h.tracking_valid = 1;
  CycleResult out;
  dut.start(state_at(model, q, 0.0));
  dut.request_bias();
  const long long before = haptel_test::allocations_this_thread();
  for (int k = 0; k < 400; ++k) {
    h.clutch = (k / 50) % 2;                                                 // engage and release
    h.T_L_H[12] = 0.0005 * k;                                                // hand moving along x of L
    h.tracking_valid = k % 97 != 0;                                          // occasional tracking loss
    const double push = (k / 100) % 2 ? 20.0 : 0.0;                          // hand contact on and off
    out = dut.cycle(state_at(model, q, k == 390 ? 500.0 : push), h, 0.008);  // one safety stop
    for (int i = 0; i < 6; ++i) q[i] += out.command.qd[i] * 0.008;
  }
  EXPECT_EQ(haptel_test::allocations_this_thread() - before, 0) << estimator;
}

}  // namespace

TEST(PipelineAlloc, StaticEstimatorCycleNeverAllocates) { expect_no_allocations("static"); }
TEST(PipelineAlloc, MomentumObserverCycleNeverAllocates) { expect_no_allocations("momentum_observer"); }
TEST(PipelineAlloc, SecondOrderObserverCycleNeverAllocates) { expect_no_allocations("momentum_observer2"); }
