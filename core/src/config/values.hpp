// Validated configuration values, addressed by dotted path ("control.ik_lambda"). Every core path is
// declared in a schema table (config/core_schema.cpp, stages/stage_schema.cpp) with type, unit, default
// and doc; the YAML loader fills a Values from the file and the defaults, so readers never see a
// missing or mistyped value.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "haptel/abi.h"

namespace haptel::config {

// One key of a schema table: the fields of a plug-in parameter's spec (abi.h), key = dotted path, and the
// values it accepts beyond its type.
struct SchemaEntry {
  const char* key;
  int32_t type;  // haptel_param_type
  const char* unit;
  const char* default_value;  // nullptr: required
  const char* doc;
  // An enum-like string's values, "fast|realtime"; a number's interval, "[0, 1e6]" or "(0, 10]", for each
  // element of a list ("inf" for no bound); nullptr: any value of the type.
  const char* valid = nullptr;
};

// The values of a string entry's `valid` list, in order ("a|b" -> {"a", "b"}); empty when there is none.
std::vector<std::string> allowed_values(const SchemaEntry& entry);

// A number entry's `valid` interval.
struct Interval {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
};
// The interval of a number entry; nullopt when it has none. Throws std::invalid_argument for a `valid`
// text that is not an interval (a schema table's mistake).
std::optional<Interval> valid_interval(const SchemaEntry& entry);

// A configuration problem, already formatted "file:line: key: what was expected".
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Values {
 public:
  void set(const std::string& path, std::string canonical_text) { values_[path] = std::move(canonical_text); }
  bool has(const std::string& path) const { return values_.count(path) != 0; }
  const std::string& string(const std::string& path) const;
  double number(const std::string& path) const;
  long long integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  std::vector<double> numbers(const std::string& path) const;
  const std::map<std::string, std::string>& all() const { return values_; }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace haptel::config
