// log.csv read back: columns by name, empty cells NaN, the torn last row of a crashed run dropped and
// said so, any other malformed row an error naming the line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "log/log_reader.hpp"

namespace fs = std::filesystem;

namespace {

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("haptel_logread_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(LogReader, ColumnsByNameWithEmptyCellsAsNaN) {
  const fs::path p = write("ok.csv", "t,q1,r1\n0,1.5,\n0.008,-2,3e-3\n");
  const auto log = haptel::log::read_log_csv(p.string());
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.column("q1")[1], -2.0);
  EXPECT_TRUE(std::isnan(log.column("r1")[0]));
  EXPECT_DOUBLE_EQ(log.column("r1")[1], 3e-3);
  EXPECT_FALSE(log.torn_tail());
  EXPECT_THROW(log.column("nope"), haptel::log::LogReadError);
  fs::remove(p);
}

TEST(LogReader, TheTornLastRowOfACrashIsDroppedAndSaidSo) {
  const fs::path p = write("torn.csv", "t,q1,q2\n0,1,2\n0.008,1,2\n0.016,1");
  const auto log = haptel::log::read_log_csv(p.string());
  EXPECT_EQ(log.rows(), 2u);
  EXPECT_TRUE(log.torn_tail());
  fs::remove(p);
}

TEST(LogReader, AMalformedRowInsideIsAnErrorNamingItsLine) {
  const fs::path p = write("bad.csv", "t,q1\n0,1\n0.008,x\n0.016,1\n");
  try {
    haptel::log::read_log_csv(p.string());
    FAIL() << "accepted";
  } catch (const haptel::log::LogReadError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":3: expected 2 numbers"), std::string::npos) << e.what();
  }
  fs::remove(p);
}
