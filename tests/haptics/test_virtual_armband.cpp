// The virtual_armband plug-in through dlopen and the C vtable: its haptics.csv, its sites, its parameter
// checks, and its live display (rendering checked character by character; auto mode on a real pty).
#include <gtest/gtest.h>

#include <thread>

#include <chrono>

#include <unistd.h>

#include <fcntl.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "armband_display.hpp"
#include "plugin_harness.hpp"
#include "pty_pair.hpp"

namespace {

namespace fs = std::filesystem;
using haptel::test::PtyPair;
using haptel_test::HapticInstance;
using haptel_test::HapticLibrary;
using haptel_test::TestHost;
using namespace std::chrono_literals;

const HapticLibrary& library() {
  static const HapticLibrary lib(HAPTEL_VIRTUAL_ARMBAND_SO);
  return lib;
}

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(VirtualArmband, TwoInstancesOfOneTrialWriteTwoFiles) {
  TempDir dir("haptel_virtual_two");
  TestHost host;
  host.set_out_dir(dir.path.string());
  {
    HapticInstance a(library(), host, {{"display", "off"}});
    HapticInstance b(library(), host, {{"display", "off"}});
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a.start(), HAPTEL_OK) << a.last_error();
    ASSERT_EQ(b.start(), HAPTEL_OK) << b.last_error();
    ASSERT_EQ(a.write(0, 0, {1.0, 0.0, 0.0, 0.0}), HAPTEL_OK);
    ASSERT_EQ(b.write(0, 0, {0.0, 0.0, 0.0, 1.0}), HAPTEL_OK);
    a.stop();
    b.stop();
  }
  const std::string first = read_file(dir.path / "haptics.csv"), second = read_file(dir.path / "haptics_2.csv");
  EXPECT_NE(first.find(",255,0,0,0"), std::string::npos) << first;
  EXPECT_NE(second.find(",0,0,0,255"), std::string::npos) << second;
  // Both gone: the next trial's single armband writes haptics.csv again.
  HapticInstance again(library(), host, {{"display", "off"}});
  ASSERT_EQ(again.start(), HAPTEL_OK);
  again.stop();
}

TEST(VirtualArmband, RecordsEveryFrameWithItsTimeAndZerosAtStop) {
  TempDir dir("haptel_virtual_csv");
  TestHost host;
  host.set_out_dir(dir.path.string());
  HapticInstance dut(library(), host, {{"display", "off"}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK) << dut.last_error();
  ASSERT_EQ(dut.write(0, 0, {1.0, 0.5, 0.25, 0.0}), HAPTEL_OK);
  ASSERT_EQ(dut.write(1, 100'000'000, {0.0, 0.0, 0.0, 1.0}), HAPTEL_OK);
  ASSERT_EQ(dut.write(0, 200'000'001, {0.2, 10 / 255.0, std::nan(""), 1.5}), HAPTEL_OK);
  host.set_now_ns(12'345'000'000);
  dut.stop();
  EXPECT_EQ(read_file(dir.path / "haptics.csv"),
            "t,site,m1,m2,m3,m4\n"
            "0.000000000,forearm,255,128,64,0\n"
            "0.100000000,upper_arm,0,0,0,255\n"
            "0.200000001,forearm,51,10,0,255\n"
            "12.345000000,forearm,0,0,0,0\n"
            "12.345000000,upper_arm,0,0,0,0\n");
  EXPECT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_E_STATE);
}

TEST(VirtualArmband, RowsAreInTimeOrderHoweverTheWriterThreadInterleaves) {
  // Frames of both sites as fast as a loop in --fast mode sends them, while the plug-in's thread drains
  // its two rings one after the other: the file must still be in time order, forearm before upper arm.
  TempDir dir("haptel_virtual_order");
  TestHost host;
  host.set_out_dir(dir.path.string());
  HapticInstance dut(library(), host, {{"display", "off"}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK) << dut.last_error();
  // 20 µs a cycle for 0.4 s: every 20 ms drain meets a stream still flowing.
  constexpr int kFrames = 20000;
  for (int k = 0; k < kFrames; ++k) {
    const int64_t t_ns = static_cast<int64_t>(k) * 8'000'000;
    ASSERT_EQ(dut.write(0, t_ns, {0.5, 0, 0, 0}), HAPTEL_OK);
    ASSERT_EQ(dut.write(1, t_ns, {0, 0.5, 0, 0}), HAPTEL_OK);
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(20);
    while (std::chrono::steady_clock::now() < until) {
    }
  }
  host.set_now_ns(int64_t{kFrames} * 8'000'000);
  dut.stop();
  std::istringstream rows(read_file(dir.path / "haptics.csv"));
  std::string line;
  std::getline(rows, line);  // header
  double last_t = -1;
  std::string last_site;
  int n = 0;
  for (; std::getline(rows, line); ++n) {
    const double t = std::stod(line.substr(0, line.find(',')));
    const std::string site = line.substr(line.find(',') + 1, line.find(',', line.find(',') + 1) - line.find(',') - 1);
    ASSERT_TRUE(t > last_t || (t == last_t && last_site == "forearm" && site == "upper_arm"))
        << "row " << n << ": " << line << " after t " << last_t << " " << last_site;
    last_t = t;
    last_site = site;
  }
  EXPECT_EQ(n, 2 * kFrames + 2);  // every frame, and the two zero frames of stop()
}

TEST(VirtualArmband, WritesNoFileWithoutOutDirOrWhenCsvIsOff) {
  TempDir dir("haptel_virtual_nocsv");
  TestHost host;  // out_dir ""
  {
    HapticInstance dut(library(), host, {{"display", "off"}});
    ASSERT_EQ(dut.start(), HAPTEL_OK);
    EXPECT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_OK);
    dut.stop();
  }
  host.set_out_dir(dir.path.string());
  {
    HapticInstance dut(library(), host, {{"display", "off"}, {"csv", "false"}});
    ASSERT_EQ(dut.start(), HAPTEL_OK);
    EXPECT_EQ(dut.write(1, 0, {1, 1, 1, 1}), HAPTEL_OK);
    dut.stop();
  }
  EXPECT_FALSE(fs::exists(dir.path / "haptics.csv"));
}

TEST(VirtualArmband, HasTwoFourMotorSitesAtTheConfiguredPeriod) {
  TestHost host;
  HapticInstance dflt(library(), host, {});
  ASSERT_TRUE(dflt.ok()) << dflt.create_error();
  const auto sites = dflt.sites();
  ASSERT_EQ(sites.size(), 2u);
  EXPECT_STREQ(sites[0].name, "forearm");
  EXPECT_STREQ(sites[1].name, "upper_arm");
  for (const auto& s : sites) {
    EXPECT_EQ(s.n_actuators, 4u);
    EXPECT_EQ(s.period_ns, 200'000'000);
  }
  HapticInstance fast(library(), host, {{"period_s", "0.05"}});
  EXPECT_EQ(fast.sites()[1].period_ns, 50'000'000);
}

TEST(VirtualArmband, BadParametersAndCallsAreRefused) {
  TestHost host;
  HapticInstance bad_display(library(), host, {{"display", "yes"}});
  EXPECT_EQ(bad_display.create_status(), HAPTEL_E_CONFIG);
  EXPECT_NE(bad_display.create_error().find("display: expected auto, on or off, got 'yes'"), std::string::npos);
  HapticInstance bad_period(library(), host, {{"period_s", "0"}});
  EXPECT_EQ(bad_period.create_status(), HAPTEL_E_CONFIG);
  EXPECT_NE(bad_period.create_error().find("period_s: expected"), std::string::npos);

  HapticInstance dut(library(), host, {{"display", "off"}});
  EXPECT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_E_STATE);  // before start
  ASSERT_EQ(dut.start(), HAPTEL_OK);
  EXPECT_EQ(dut.write(2, 0, {1, 1, 1, 1}), HAPTEL_E_CONFIG);
  EXPECT_EQ(dut.write(0, 0, {1, 1}), HAPTEL_E_CONFIG);
}

TEST(VirtualArmbandDisplay, RendersOneBarPerMotor) {
  using haptel::virtual_armband::render_site_line;
  // 255 -> 8 cells; 128 -> 128*8/255 = 4.02 -> 4; 1 -> 0.03 cells, shown as 1 (never hide a vibration);
  // 48 -> 1.51 -> 2.
  EXPECT_EQ(render_site_line("forearm", {255, 128, 1, 0}, false),
            "forearm   1[########]255 2[####....]128 3[#.......]  1 4[........]  0");
  EXPECT_EQ(render_site_line("upper_arm", {0, 48, 0, 0}, false),
            "upper_arm 1[........]  0 2[##......] 48 3[........]  0 4[........]  0");
  EXPECT_EQ(render_site_line("forearm", {0, 255, 0, 0}, true),
            "forearm   1[........]  0 2[\033[1;33m########\033[0m]255 3[........]  0 4[........]  0");
}

TEST(VirtualArmbandDisplay, RedrawsInPlace) {
  using haptel::virtual_armband::render_refresh;
  const std::string lines[2] = {"A", "B"};
  EXPECT_EQ(render_refresh(lines, 2, true), "\rA\n\rB\n");
  EXPECT_EQ(render_refresh(lines, 2, false), "\033[2F\r\033[2KA\n\r\033[2KB\n");
}

// auto: bars only when the run is realtime AND stdout is a terminal. stdout is pointed at a real pty.
class StdoutOnPty {
 public:
  StdoutOnPty() {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    fd_ = ::open(pty_.slave_path().c_str(), O_WRONLY | O_NOCTTY);
    ::dup2(fd_, STDOUT_FILENO);
  }
  ~StdoutOnPty() {
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
    ::close(fd_);
  }
  const PtyPair& pty() const { return pty_; }

 private:
  PtyPair pty_;
  int saved_ = -1, fd_ = -1;
};

TEST(VirtualArmbandDisplay, AutoShowsLiveBarsInARealtimeTerminalRun) {
  std::string shown;
  {
    StdoutOnPty term;
    TestHost host;
    host.set_realtime(true);
    HapticInstance dut(library(), host, {});
    ASSERT_TRUE(dut.ok()) << dut.create_error();
    ASSERT_EQ(dut.start(), HAPTEL_OK);
    ASSERT_EQ(dut.write(1, 0, {0.0, 1.0, 0.0, 0.0}), HAPTEL_OK);
    const std::string expected_bar = "2[\033[1;33m########\033[0m]255";
    const auto guard = std::chrono::steady_clock::now() + 5s;
    while (shown.find(expected_bar) == std::string::npos && std::chrono::steady_clock::now() < guard) {
      const auto got = term.pty().read_exact(1, 20ms);
      shown.append(got.begin(), got.end());
      const auto more = term.pty().read_available();
      shown.append(more.begin(), more.end());
    }
    dut.stop();
  }
  EXPECT_NE(shown.find("upper_arm 1[........]  0 2[\033[1;33m########\033[0m]255"), std::string::npos) << shown;
  EXPECT_NE(shown.find("forearm   1[........]  0"), std::string::npos) << shown;
}

TEST(VirtualArmbandDisplay, AutoStaysQuietInFastRuns) {
  std::string shown;
  {
    StdoutOnPty term;
    TestHost host;  // realtime = 0
    HapticInstance dut(library(), host, {});
    ASSERT_EQ(dut.start(), HAPTEL_OK);
    ASSERT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_OK);
    dut.stop();  // after stop() every byte the plug-in wrote is already in the pty
    const auto got = term.pty().read_available();
    shown.assign(got.begin(), got.end());
  }
  EXPECT_EQ(shown, "");
}

}  // namespace
