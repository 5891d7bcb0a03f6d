#include "log/log_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

namespace haptel::log {

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',')
      out.emplace_back();
    else if (c != '\r')
      out.back() += c;
  }
  return out;
}

bool parse_cell(const std::string& text, double& value) {
  if (text.empty()) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (text == "nan" || text == "-nan") {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

int LogTable::index(const std::string& name) const {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  return -1;
}

const std::vector<double>& LogTable::column(const std::string& name) const {
  const int i = index(name);
  if (i < 0) throw LogReadError(file_ + ": no column '" + name + "'");
  return columns_[static_cast<std::size_t>(i)];
}

LogTable read_log_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw LogReadError(path + ": cannot read");
  LogTable t;
  t.file_ = path;
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw LogReadError(path + ":1: expected the header row");
  t.names_ = split(line);
  t.columns_.resize(t.names_.size());
  std::string next;
  bool have_next = static_cast<bool>(std::getline(in, next));
  for (std::size_t number = 2; have_next; ++number) {
    line = std::move(next);
    have_next = static_cast<bool>(std::getline(in, next));
    const std::vector<std::string> cells = split(line);
    std::vector<double> values(cells.size());
    bool ok = cells.size() == t.names_.size();
    for (std::size_t c = 0; ok && c < cells.size(); ++c) ok = parse_cell(cells[c], values[c]);
    if (!ok) {
      if (!have_next) {  // the row a crash cut short
        t.torn_tail_ = true;
        break;
      }
      throw LogReadError(path + ":" + std::to_string(number) + ": expected " + std::to_string(t.names_.size()) +
                         " numbers, got '" + line.substr(0, 80) + "'");
    }
    for (std::size_t c = 0; c < cells.size(); ++c) t.columns_[c].push_back(values[c]);
  }
  return t;
}

}  // namespace haptel::log
