// Reads a trial's log.csv back into columns, for the report, the study's tables and the tools. An
// empty cell (a value the run did not have, e.g. r1..r6 without the observer) reads as NaN. The last
// row of a log a crash cut short is dropped; any other malformed row is an error naming file and line.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace haptel::log {

struct LogReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class LogTable {
 public:
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  const std::vector<std::string>& names() const { return names_; }
  bool has(const std::string& name) const { return index(name) >= 0; }
  // Throws LogReadError naming the file when there is no such column.
  const std::vector<double>& column(const std::string& name) const;
  const std::string& file() const { return file_; }
  // The file ended in a row cut short (a crashed run), which was dropped.
  bool torn_tail() const { return torn_tail_; }

 private:
  friend LogTable read_log_csv(const std::string& path);
  int index(const std::string& name) const;

  std::string file_;
  bool torn_tail_ = false;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;  // columns_[c][row]
};

LogTable read_log_csv(const std::string& path);

}  // namespace haptel::log
