#include "loop/truth_worker.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <string>

namespace haptel::loop {

namespace {
// How long an idle worker polls before it sleeps. A loop running faster than real time posts again
// within a few hundred microseconds, and waking a sleeping worker costs the loop thread a futex system
// call per cycle (expensive under virtualisation); at real time the worker sleeps most of each cycle.
constexpr std::chrono::microseconds kPollBeforeSleeping{500};
}  // namespace

TruthWorker::TruthWorker(truth::GroundTruth& truth, std::size_t max_contacts) : truth_(truth), contacts_(max_contacts) {
  thread_ = std::thread([this] { run(); });
}

TruthWorker::~TruthWorker() {
  // Waiting on an atomic returns only once its value changed, so quitting is a state of its own. A job
  // still posted is left undone; a running one finishes first.
  for (;;) {
    uint32_t s = state_.load(std::memory_order_acquire);
    if (s == kRunning) {  // the worker's store of kDone must not overwrite kQuit
      state_.wait(s, std::memory_order_acquire);
      continue;
    }
    if (state_.compare_exchange_weak(s, kQuit, std::memory_order_acq_rel)) break;
  }
  state_.notify_all();
  thread_.join();
}

void TruthWorker::post(const Eigen::Matrix<double, 6, 1>& q, std::span<const haptel_true_contact> contacts,
                       const Eigen::Vector3d& target_p_B, log::LogRow& row) {
  if (state_.load(std::memory_order_acquire) != kIdle)
    throw std::logic_error("ground truth worker: the previous job was not collected");
  if (contacts.size() > contacts_.size())
    throw std::length_error("ground truth worker: " + std::to_string(contacts.size()) + " contacts, room for " +
                            std::to_string(contacts_.size()));
  q_ = q;
  target_p_B_ = target_p_B;
  std::copy(contacts.begin(), contacts.end(), contacts_.begin());
  n_contacts_ = contacts.size();
  row_ = &row;
  state_.store(kPosted, std::memory_order_release);
  state_.notify_one();  // no system call while the worker polls
}

TruthWorker::Maxima TruthWorker::collect() {
  uint32_t s = kPosted;
  if (state_.compare_exchange_strong(s, kRunning, std::memory_order_acquire)) {
    compute();  // the worker had not started it: no point waiting for a thread that is not running
    ++taken_back_;
  } else if (s == kIdle) {
    return {};
  } else {
    while ((s = state_.load(std::memory_order_acquire)) != kDone) state_.wait(s, std::memory_order_acquire);
  }
  state_.store(kIdle, std::memory_order_relaxed);
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
  return maxima_;
}

void TruthWorker::compute() {
  try {
    const std::span<const haptel_true_contact> contacts(contacts_.data(), n_contacts_);
    if (target_p_B_.allFinite()) truth_.set_target_position(target_p_B_);
    truth_.update(q_, contacts, *row_);
    maxima_ = {};
    if (truth_.forces_known()) {
      maxima_.f_w_norm = truth_.sample().f_hand_B.norm();
      maxima_.tau_k_norm = truth::true_arm_torque(truth_, contacts).norm();
    }
  } catch (...) {
    error_ = std::current_exception();
  }
}

void TruthWorker::run() {
  for (;;) {
    const auto poll_until = std::chrono::steady_clock::now() + kPollBeforeSleeping;
    uint32_t s;
    while ((s = state_.load(std::memory_order_acquire)) != kPosted && s != kQuit) {
      if (std::chrono::steady_clock::now() < poll_until)
        std::this_thread::yield();  // leaves the core to any other runnable thread
      else
        state_.wait(s, std::memory_order_acquire);
    }
    if (s == kQuit) return;
    if (!state_.compare_exchange_strong(s, kRunning, std::memory_order_acquire)) continue;  // collect() took it
    compute();
    state_.store(kDone, std::memory_order_release);
    state_.notify_all();  // the loop in collect(), or the destructor
  }
}

}  // namespace haptel::loop
