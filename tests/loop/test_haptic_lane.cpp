// The haptic lane's schedule, against the capture_haptic fixture plug-in (a real .so): frames at the
// site period on a fixed grid, at once on a silent->active onset, peak-hold between frames.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "loop/haptic_lane.hpp"
#include "plugin/instances.hpp"

namespace fs = std::filesystem;
using namespace haptel;

namespace {

struct Frame {
  long long t_ns;
  unsigned site;
  double m[4];
};

class Lane : public ::testing::Test {
 protected:
  void SetUp() override {
    file_ = fs::temp_directory_path() / ("haptel_lane_" + std::to_string(::getpid()) + ".csv");
    std::string reason;
    ASSERT_TRUE(
        plugin::load_plugin_file(std::string(HAPTEL_LOOP_FIXTURE_DIR) + "/libloopfix_capture_haptic.so", info_, reason))
        << reason;
    host_.struct_size = sizeof(host_);
  }
  void TearDown() override { fs::remove(file_); }

  // Runs `cycles` control cycles of `dt_ns`, channels given per cycle by `at`.
  std::vector<Frame> run(bool peak_hold, int64_t dt_ns, int cycles, double period_s,
                         const std::function<stages::HapticChannels(int64_t)>& at) {
    plugin::ParamSet params({{"file", file_.string()}, {"period_s", std::to_string(period_s)}});
    {
      plugin::HapticInstance dev(info_, &host_, params);
      std::vector<loop::HapticLane::Site> sites;
      const auto s = dev.sites();
      for (uint32_t i = 0; i < s.size(); ++i) {
        loop::HapticLane::Site site;
        site.device = &dev;
        site.index = i;
        site.name = s[i].name;
        site.n_actuators = s[i].n_actuators;
        site.period_ns = s[i].period_ns;
        site.channel = loop::channel_of_site(site.name);
        sites.push_back(site);
      }
      loop::HapticLane lane(std::move(sites), peak_hold);
      for (int k = 0; k < cycles; ++k) lane.update(k * dt_ns, at(k * dt_ns));
    }
    std::vector<Frame> out;
    std::ifstream in(file_);
    for (std::string line; std::getline(in, line);) {
      Frame f{};
      if (std::sscanf(line.c_str(), "%lld,%u,%lf,%lf,%lf,%lf", &f.t_ns, &f.site, &f.m[0], &f.m[1], &f.m[2], &f.m[3]) ==
              6 &&
          f.site == 0)
        out.push_back(f);
    }
    return out;
  }

  static stages::HapticChannels forearm(double m1, bool active) {
    stages::HapticChannels c;
    c.forearm = {m1, 0, 0, 0};
    c.forearm_active = active;
    return c;
  }

  fs::path file_;
  plugin::PluginInfo info_;
  haptel_host host_{};
};

constexpr int64_t kMs = 1000000;

}  // namespace

TEST_F(Lane, SilentChannelGetsZeroFramesEveryPeriod) {
  const auto frames = run(true, 8 * kMs, 126, 0.2, [](int64_t) { return forearm(0, false); });
  ASSERT_EQ(frames.size(), 6u);  // t = 0, 200, ..., 1000 ms (cycle 125 is t = 1000 ms)
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].t_ns, static_cast<long long>(i) * 200 * kMs);
    EXPECT_EQ(frames[i].m[0], 0.0);
  }
}

TEST_F(Lane, OnsetIsSentAtOnceAndRestartsTheGrid) {
  // active from t = 104 ms on
  const auto frames =
      run(true, 8 * kMs, 60, 0.2, [](int64_t t) { return forearm(t >= 104 * kMs ? 255 : 0, t >= 104 * kMs); });
  ASSERT_GE(frames.size(), 3u);
  EXPECT_EQ(frames[0].t_ns, 0);
  EXPECT_EQ(frames[1].t_ns, 104 * kMs);
  EXPECT_DOUBLE_EQ(frames[1].m[0], 1.0);
  EXPECT_EQ(frames[2].t_ns, 304 * kMs);
}

TEST_F(Lane, ReactivationWithinAPeriodIsASecondOnset) {
  const auto frames = run(true, 8 * kMs, 30, 0.2, [](int64_t t) {
    const bool on = (t >= 40 * kMs && t < 64 * kMs) || t >= 120 * kMs;
    return forearm(on ? 100 : 0, on);
  });
  ASSERT_GE(frames.size(), 3u);
  EXPECT_EQ(frames[1].t_ns, 40 * kMs);
  EXPECT_EQ(frames[2].t_ns, 120 * kMs);
}

TEST_F(Lane, PeakHoldKeepsAShortImpactLatestDropsIt) {
  // a 24 ms bump at 100 ms that is not above threshold (no onset): only the periodic frame can show it
  auto bump = [](int64_t t) { return forearm(t >= 96 * kMs && t < 120 * kMs ? 90 : 0, false); };
  const auto held = run(true, 8 * kMs, 30, 0.2, bump);
  ASSERT_GE(held.size(), 2u);
  EXPECT_EQ(held[1].t_ns, 200 * kMs);
  EXPECT_NEAR(held[1].m[0], 90.0 / 255.0, 1e-6);
  const auto latest = run(false, 8 * kMs, 30, 0.2, bump);
  ASSERT_GE(latest.size(), 2u);
  EXPECT_EQ(latest[1].m[0], 0.0);
}

TEST_F(Lane, PeriodicFramesDoNotDriftWhenThePeriodIsNotAMultipleOfTheCycle) {
  const auto frames = run(true, 3 * kMs, 2001, 0.2, [](int64_t) { return forearm(0, false); });
  ASSERT_EQ(frames.size(), 31u);  // 0 .. 6000 ms in 200 ms steps
  // each frame is sent at the first cycle at or after its grid point k * 200 ms
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const long long grid = static_cast<long long>(k) * 200 * kMs;
    EXPECT_GE(frames[k].t_ns, grid);
    EXPECT_LT(frames[k].t_ns, grid + 3 * kMs);
  }
}
