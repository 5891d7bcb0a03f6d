// Every key of the three schema tables (core, pipeline, ground truth) says what it accepts: each number
// an interval, its default inside it; each list of allowed strings holding its default. So no value the
// loader lets through is one the code would clamp, ignore or divide by.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <vector>

#include "config/trial_config.hpp"
#include "stages/stage_config.hpp"
#include "truth/ground_truth.hpp"

using haptel::config::SchemaEntry;

namespace {

std::vector<SchemaEntry> all_entries() {
  std::vector<SchemaEntry> out;
  for (const auto& table :
       {haptel::config::core_schema(), haptel::stages::stage_schema(), haptel::truth::truth_schema()})
    out.insert(out.end(), table.begin(), table.end());
  return out;
}

}  // namespace

TEST(Schemas, EveryNumberHasAnIntervalHoldingItsDefault) {
  int numbers = 0;
  for (const SchemaEntry& e : all_entries()) {
    if (e.type != HAPTEL_PARAM_NUMBER && e.type != HAPTEL_PARAM_INT && e.type != HAPTEL_PARAM_NUMBER_LIST) continue;
    ++numbers;
    const auto interval = haptel::config::valid_interval(e);
    ASSERT_TRUE(interval.has_value()) << e.key << " has no interval";
    if (e.default_value == nullptr) continue;
    std::stringstream items(e.default_value);
    for (std::string item; std::getline(items, item, ',');)
      EXPECT_TRUE(interval->contains(std::stod(item)))
          << e.key << ": default " << e.default_value << " outside " << e.valid;
  }
  EXPECT_GT(numbers, 35);
}

TEST(Schemas, EveryAllowedListHoldsItsDefault) {
  for (const SchemaEntry& e : all_entries()) {
    const auto allowed = haptel::config::allowed_values(e);
    if (allowed.empty() || e.default_value == nullptr) continue;
    EXPECT_NE(std::find(allowed.begin(), allowed.end(), e.default_value), allowed.end()) << e.key;
  }
}

TEST(Schemas, IntervalsReadOpenAndClosedEnds) {
  const SchemaEntry half_open{"k", HAPTEL_PARAM_NUMBER, "", "1", "doc", "(0, 10]"};
  const auto iv = haptel::config::valid_interval(half_open);
  ASSERT_TRUE(iv.has_value());
  EXPECT_FALSE(iv->contains(0.0));
  EXPECT_TRUE(iv->contains(1e-12));
  EXPECT_TRUE(iv->contains(10.0));
  EXPECT_FALSE(iv->contains(10.000001));
  EXPECT_FALSE(iv->contains(std::nan("")));
  const SchemaEntry unbounded{"k", HAPTEL_PARAM_NUMBER, "", "1", "doc", "[0, inf)"};
  EXPECT_TRUE(haptel::config::valid_interval(unbounded)->contains(1e300));
  const SchemaEntry broken{"k", HAPTEL_PARAM_NUMBER, "", "1", "doc", "0..10"};
  EXPECT_THROW(haptel::config::valid_interval(broken), std::invalid_argument);
}
