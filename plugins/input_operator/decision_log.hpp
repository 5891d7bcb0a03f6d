// What the operator perceived and decided, and when: kept in memory during the trial (no I/O in the
// control loop) and written as operator.csv into the trial's folder at the end, so a trial can be
// explained, not only scored.
#pragma once

#include <string>
#include <vector>

namespace haptel::op {

class DecisionLog {
 public:
  void add(double t_s, const std::string& event, const std::string& detail);
  const std::vector<std::string>& rows() const { return rows_; }
  // Writes `path` (CSV: t_s,event,detail); returns false with the reason on failure.
  bool write(const std::string& path, std::string& why) const;

 private:
  std::vector<std::string> rows_;
};

}  // namespace haptel::op
