// End to end: in a --realtime trial, the framed packets the armband_serial plug-in writes
// to each armband's serial port (real pseudo-terminals) are exactly Eq. 14 applied to the logged w_w
// (forearm) and w_k (upper arm) at the send times of the haptic schedule (every period_s on a fixed grid,
// and at once on a silent -> active onset; `haptic_map.hold: latest`), then the all-zero packet at stop.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "wire_format.h"

namespace fs = std::filesystem;

namespace {

using Frame = std::array<int, 4>;

struct Pty {
  int master = -1, slave = -1;
  std::string path;
  Pty() {
    termios raw{};
    cfmakeraw(&raw);
    if (openpty(&master, &slave, nullptr, &raw, nullptr) == 0) path = ttyname(slave);
  }
  ~Pty() {
    if (master >= 0) close(master);
    if (slave >= 0) close(slave);
  }
};

// Eq. 14 with the paper's constants: 5 N threshold on |f|, 15 per newton, clamped to a byte.
Frame eq14(double fx, double fy, double fz, bool& active) {
  active = std::sqrt(fx * fx + fy * fy + fz * fz) > 5.0;
  if (!active) return {0, 0, 0, 0};
  auto byte = [](double v) { return static_cast<int>(std::clamp(std::round(15.0 * v), 0.0, 255.0)); };
  return {byte(std::max(0.0, fx)), byte(-std::min(0.0, fx)), byte(std::max(0.0, fy)), byte(-std::min(0.0, fy))};
}

std::vector<Frame> parse_framed(const std::vector<uint8_t>& bytes) {
  std::vector<Frame> out;
  for (std::size_t i = 0; i + HAPTEL_ARMBAND_FRAMED_LEN <= bytes.size();) {
    if (bytes[i] != HAPTEL_ARMBAND_START ||
        haptel_armband_crc8(&bytes[i], HAPTEL_ARMBAND_OFS_CRC) != bytes[i + HAPTEL_ARMBAND_OFS_CRC]) {
      ++i;
      continue;
    }
    out.push_back({bytes[i + 2], bytes[i + 3], bytes[i + 4], bytes[i + 5]});
    i += HAPTEL_ARMBAND_FRAMED_LEN;
  }
  return out;
}

}  // namespace

TEST(ArmbandTrial, BytesOnTheWireAreEq14OfTheLoggedWrenchesAtTheSendTimes) {
  Pty forearm, upper;
  ASSERT_FALSE(forearm.path.empty());
  ASSERT_FALSE(upper.path.empty());
  const fs::path dir = fs::temp_directory_path() / ("haptel_armband_trial_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The fake backend reports no motor currents, so the arm channel carries g(q) as contact torque: the
  // upper-arm armband is busy all along, the forearm one while the scripted 8.5 N push lasts.
  std::ofstream(dir / "trial.yaml")
      << "backend: {plugin: fake, wrench_S: [8, -3, 0, 0, 0, 0], wrench_start_s: 0.3, wrench_end_s: 0.7}\n"
      << "input: {plugin: scripted_input, clutch_on_s: 100}\n"
      << "haptics:\n  - {plugin: armband_serial, format: framed, period_s: 0.05, forearm_port: " << forearm.path
      << ", upper_arm_port: " << upper.path << "}\n"
      << "haptic_map: {hold: latest}\n"
      << "robot: {urdf: " << HAPTEL_SOURCE_DIR << "/assets/urdf/ur5.urdf}\n";

  std::atomic<bool> done{false};
  std::vector<uint8_t> bytes_fa, bytes_ua;
  std::thread reader([&] {
    pollfd fds[2] = {{forearm.master, POLLIN, 0}, {upper.master, POLLIN, 0}};
    uint8_t buf[512];
    int quiet_after_done = 0;
    while (quiet_after_done < 5) {
      const int n = poll(fds, 2, 50);
      if (n <= 0) {
        if (done.load()) ++quiet_after_done;
        continue;
      }
      for (int k = 0; k < 2; ++k) {
        if (!(fds[k].revents & POLLIN)) continue;
        const ssize_t got = read(fds[k].fd, buf, sizeof(buf));
        if (got > 0) (k == 0 ? bytes_fa : bytes_ua).insert((k == 0 ? bytes_fa : bytes_ua).end(), buf, buf + got);
      }
    }
  });
  const std::string cmd = "HAPTEL_PLUGIN_PATH=" HAPTEL_LOOP_FIXTURE_DIR " " HAPTEL_EXE " run " +
                          (dir / "trial.yaml").string() + " --realtime --duration 1.0 -q --out " +
                          (dir / "out").string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  done.store(true);
  reader.join();
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);

  // Replay the schedule on the log.
  std::ifstream log(dir / "out" / "log.csv");
  std::string header;
  std::getline(log, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string n; std::getline(hs, n, ',');) names.push_back(n);
  auto col = [&](const std::string& n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  struct Schedule {
    double next = 0.0;
    bool was_active = false;
    std::vector<Frame> frames;
    void cycle(double t, const Frame& f, bool active) {
      const bool onset = active && !was_active;
      was_active = active;
      if (onset) {
        frames.push_back(f);
        next = t + 0.05;
      } else if (t >= next - 1e-9) {
        frames.push_back(f);
        next += 0.05;
        if (next <= t) next = t + 0.05;
      }
    }
  } fa, ua;
  for (std::string line; std::getline(log, line);) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(c.empty() ? 0.0 : std::stod(c));
    bool a_fa = false, a_ua = false;
    const Frame f_fa = eq14(v[col("ww_fx")], v[col("ww_fy")], v[col("ww_fz")], a_fa);
    const Frame f_ua = eq14(v[col("wk_fx")], v[col("wk_fy")], v[col("wk_fz")], a_ua);
    fa.cycle(v[col("t")], f_fa, a_fa);
    ua.cycle(v[col("t")], f_ua, a_ua);
  }
  const std::vector<Frame> got_fa = parse_framed(bytes_fa), got_ua = parse_framed(bytes_ua);
  const Frame zero{0, 0, 0, 0};
  for (const auto* pair : {&fa, &ua}) ASSERT_GT(pair->frames.size(), 15u);
  // what was sent = the schedule's frames, then zero packets on the way out (the lane's and stop()'s)
  auto strip_trailing_zeros = [&](std::vector<Frame> v, std::size_t keep) {
    while (v.size() > keep && v.back() == zero) v.pop_back();
    return v;
  };
  ASSERT_FALSE(got_fa.empty());
  EXPECT_EQ(got_fa.back(), zero);
  EXPECT_EQ(got_ua.back(), zero);
  EXPECT_EQ(strip_trailing_zeros(got_fa, fa.frames.size()), fa.frames);
  EXPECT_EQ(strip_trailing_zeros(got_ua, ua.frames.size()), ua.frames);
  bool pushed = false;
  for (const auto& f : fa.frames) pushed = pushed || (f == Frame{120, 0, 0, 45});
  EXPECT_TRUE(pushed) << "the 8 N / -3 N push should read as motors 1 and 4 (Eq. 14: 15*8 = 120, 15*3 = 45)";
  fs::remove_all(dir);
}
