// A trial's log.csv as a table (header names -> columns, one row of numbers per cycle; empty fields NaN),
// for tests that run the real `haptel run` and read back what it wrote.
#pragma once

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace haptel_test {

struct LogTable {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  bool has(const std::string& name) const { return column.count(name) != 0; }
  double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

inline LogTable read_log(const std::filesystem::path& path) {
  LogTable log;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) log.column.emplace(name, log.column.size());
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(f.empty() ? std::nan("") : std::stod(f));
    log.rows.push_back(std::move(row));
  }
  return log;
}

}  // namespace haptel_test
