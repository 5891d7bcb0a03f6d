// The ground truth's configuration keys (truth.*), their defaults and how they are read.
#include <cmath>
#include <sstream>

#include "truth/ground_truth.hpp"

namespace haptel::truth {

namespace {

constexpr config::SchemaEntry kTruthSchema[] = {
    {"truth.enabled", HAPTEL_PARAM_BOOL, "", "true",
     "compute the FCL ground truth each cycle and log the gt_* columns"},
    {"truth.epsilon", HAPTEL_PARAM_NUMBER, "m", "0.001",
     "a link closer than this to an object is in contact (penetration always is)", "[0, 1]"},
    {"truth.distance_cutoff", HAPTEL_PARAM_NUMBER, "m", "0.1",
     "distances beyond this are not computed; gt_dist saturates here", "(0, 10]"},
    {"truth.hand_from_link", HAPTEL_PARAM_STRING, "", "hand",
     "this link and every link distal to it are the hand channel (forearm armband), the others the arm channel. Paper: "
     "what is "
     "distal to the F/T sensor, i.e. what loads its measuring face; the sensor's own housing (ft_sensor) is on the "
     "robot side"},
    {"truth.ignore_links", HAPTEL_PARAM_STRING, "", "base_link",
     "comma-separated links that are never a contact (the fixed base)"},
    {"truth.ignore_pairs", HAPTEL_PARAM_STRING, "", "shoulder_link:table",
     "comma-separated link:object pairs that are never a contact (the shoulder housing rests at the table top by "
     "design)"},
};

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    if (b != std::string::npos) out.push_back(item.substr(b, e - b + 1));
  }
  return out;
}

}  // namespace

std::span<const config::SchemaEntry> truth_schema() { return kTruthSchema; }

config::Values default_truth_values() {
  config::Values v;
  for (const auto& e : truth_schema()) v.set(e.key, e.default_value ? e.default_value : "");
  return v;
}

TruthConfig read_truth_config(const config::Values& v) {
  using config::ConfigError;
  TruthConfig c;
  c.enabled = v.boolean("truth.enabled");
  c.world.epsilon = v.number("truth.epsilon");
  if (!std::isfinite(c.world.epsilon) || c.world.epsilon < 0.0)
    throw ConfigError("truth.epsilon: expected a distance >= 0 m, got '" + v.string("truth.epsilon") + "'");
  c.world.distance_cutoff = v.number("truth.distance_cutoff");
  if (!std::isfinite(c.world.distance_cutoff) || c.world.distance_cutoff <= 0.0)
    throw ConfigError("truth.distance_cutoff: expected a positive distance in m, got '" +
                      v.string("truth.distance_cutoff") + "'");
  c.hand_from_link = v.string("truth.hand_from_link");
  c.ignore_links = split(v.string("truth.ignore_links"), ',');
  c.ignore_pairs.clear();
  for (const auto& pair : split(v.string("truth.ignore_pairs"), ',')) {
    const auto parts = split(pair, ':');
    if (parts.size() != 2)
      throw ConfigError("truth.ignore_pairs: expected link:object pairs separated by commas, got '" + pair + "'");
    c.ignore_pairs.emplace_back(parts[0], parts[1]);
  }
  return c;
}

}  // namespace haptel::truth
