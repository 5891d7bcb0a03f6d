// The contact benchmark's targets (for the momentum observer, at the default noise and model
// mismatch), checked against one run's figures. Where a target is missed, the check says by how much
// and why, from counts of the same run: the share of the misses whose true joint torque never reached
// the estimator's isolation thresholds (contacts a joint-torque estimator at those thresholds cannot
// see), the slow events whose torque was there from the onset (the estimator's response took the time),
// and the direction ceiling (what the true contact force itself scores through the same map).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bench/contact_bench.hpp"

namespace haptel::bench {

struct TargetCheck {
  std::string metric;       // the metrics.json key, or wall_s
  double value = 0;         // this run's figure, in the key's unit (NaN when undefined)
  double limit = 0;         // the target's bound, same unit
  bool at_least = true;     // the figure must be >= limit (else <=)
  std::string target;       // the bound as text, e.g. ">= 99 %"
  std::string measured;     // the figure as text, e.g. "98.40 %"
  std::optional<bool> met;  // empty: this run cannot tell (e.g. wall time of a run of other size)
  std::string margin;       // "missed by 0.60 points"; empty when met
  std::string why;          // the measured reason, from this run's counts
};

// The targets of the estimator named momentum_observer; empty when the run did not score it.
// `metrics`: compute_metrics of every estimator of the run, in the run's order.
std::vector<TargetCheck> target_checks(const ContactBenchRun& run, const std::vector<EstimatorMetrics>& metrics);

}  // namespace haptel::bench
