// The ground truth of one cycle computed on a thread of its own, so that its FCL queries (~13 us per
// cycle) overlap the backend's next read_state() — the physics steps of a simulation, the wait for the
// robot's next packet on real hardware — instead of adding to the loop's critical path. The ground truth
// is an observer only (it never feeds the estimators or the command), so running it one step behind the
// loop changes no result: the loop collects cycle k's ground truth before it finishes cycle k.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <limits>
#include <span>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "haptel/backend_abi.h"
#include "log/log_row.hpp"
#include "truth/ground_truth.hpp"

namespace haptel::loop {

class TruthWorker {
 public:
  // The true-force maxima of one cycle (the summary's true_max_* figures); zero when forces are unknown.
  struct Maxima {
    double f_w_norm = 0;
    double tau_k_norm = 0;
  };

  // Starts the thread. max_contacts bounds the backend contacts one job may carry (preallocated: the loop
  // allocates nothing per cycle).
  TruthWorker(truth::GroundTruth& truth, std::size_t max_contacts);
  ~TruthWorker();
  TruthWorker(const TruthWorker&) = delete;
  TruthWorker& operator=(const TruthWorker&) = delete;

  // Hands over one cycle: q, the backend's true contacts and the target object's position (the ball
  // moves; NaN = unknown, keep the scene's) are copied; the gt_* columns of `row` are written by the
  // worker, so the caller must not touch `row` until collect() returns. One job at a time.
  void post(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> contacts,
            const Eigen::Vector3d& target_p_B, log::LogRow& row);
  // The posted job's result: computed here if the worker has not started it yet (it may be descheduled,
  // e.g. by the camera's thread on a busy machine), else waited for. Rethrows what the ground truth threw
  // (the loop then stops the robot).
  Maxima collect();
  // Jobs collect() ran itself because the worker had not started them (no free core at that moment).
  uint64_t taken_back() const { return taken_back_; }

 private:
  enum State : uint32_t { kIdle, kPosted, kRunning, kDone, kQuit };
  void run();
  void compute();  // the job, by whichever thread claimed it

  truth::GroundTruth& truth_;
  Eigen::Matrix<double, 6, 1> q_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector3d target_p_B_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  std::vector<haptel_true_contact> contacts_;
  std::size_t n_contacts_ = 0;
  log::LogRow* row_ = nullptr;
  Maxima maxima_;
  uint64_t taken_back_ = 0;  // loop thread only
  std::exception_ptr error_;

  // Who owns the job: posted by the loop, claimed (Posted -> Running) by the worker or by collect(). The
  // release/acquire pairs publish the job's inputs and its results. 32 bits, so waiting is a plain futex.
  std::atomic<uint32_t> state_{kIdle};
  std::thread thread_;
};

}  // namespace haptel::loop
