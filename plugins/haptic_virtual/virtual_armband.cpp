// HAPTIC plug-in "virtual_armband": the paper's two armbands (forearm, upper arm; four motors each) for
// runs without hardware. It records every frame with its time in <out_dir>/haptics.csv and, in an
// interactive run (realtime and stdout a terminal), shows both armbands live as intensity bars.
// write() only pushes into a ring; the file and the terminal are served by the plug-in's own thread.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "armband_display.hpp"
#include "frame_ring.hpp"
#include "haptel/sdk/output_file.hpp"
#include "haptel/sdk/plugin.hpp"

namespace haptel::virtual_armband {
namespace {

constexpr haptel_param_spec kParams[] = {
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.2", "frame period of each armband, 0.01 to 1 (paper: 0.2)"},
    {"display", HAPTEL_PARAM_STRING, "", "auto",
     "live intensity bars on stdout: auto (realtime run and stdout is a terminal), on, off"},
    {"csv", HAPTEL_PARAM_BOOL, "", "true", "write <out_dir>/haptics.csv (t, site, m1..m4) when the run has an out_dir"},
};

constexpr const char* kSiteNames[] = {"forearm", "upper_arm"};
constexpr std::size_t kSites = 2;
constexpr std::size_t kRingCapacity = 1 << 14;  // per site; drained every 20 ms
constexpr auto kDrainPeriod = std::chrono::milliseconds(20);
constexpr auto kDisplayPeriod = std::chrono::milliseconds(100);  // <= 10 Hz

uint8_t to_byte(double x) {
  if (!(x > 0.0)) return 0;  // NaN -> off
  if (x >= 1.0) return 255;
  return static_cast<uint8_t>(std::lround(255.0 * x));
}

uint32_t pack(const std::array<uint8_t, 4>& m) {
  return uint32_t{m[0]} | uint32_t{m[1]} << 8 | uint32_t{m[2]} << 16 | uint32_t{m[3]} << 24;
}
std::array<uint8_t, 4> unpack(uint32_t v) {
  return {static_cast<uint8_t>(v), static_cast<uint8_t>(v >> 8), static_cast<uint8_t>(v >> 16),
          static_cast<uint8_t>(v >> 24)};
}

// Two armband instances of one trial must not write one file: the first takes haptics.csv, the next
// haptics_2.csv, and so on, while it lives.
std::mutex& csv_paths_mutex() {
  static std::mutex m;
  return m;
}
std::vector<std::string>& claimed_csv_paths() {
  static std::vector<std::string> paths;
  return paths;
}
std::string claim_csv_path(const std::string& out_dir) {
  std::lock_guard lock(csv_paths_mutex());
  auto& claimed = claimed_csv_paths();
  for (int n = 1;; ++n) {
    const std::string name = n == 1 ? "haptics.csv" : "haptics_" + std::to_string(n) + ".csv";
    const std::string path = (std::filesystem::path(out_dir) / name).string();
    if (std::find(claimed.begin(), claimed.end(), path) == claimed.end()) {
      claimed.push_back(path);
      return path;
    }
  }
}
void release_csv_path(const std::string& path) {
  std::lock_guard lock(csv_paths_mutex());
  auto& claimed = claimed_csv_paths();
  claimed.erase(std::remove(claimed.begin(), claimed.end(), path), claimed.end());
}

class VirtualArmband final : public sdk::HapticDevice {
 public:
  VirtualArmband(const sdk::Host& host, const sdk::Params& p) : host_(host) {
    const double period_s = p.number("period_s");
    if (!std::isfinite(period_s) || period_s < 0.01 || period_s > 1.0)
      throw sdk::ConfigError("period_s: expected a number of seconds in [0.01, 1], got " + p.string("period_s"));
    period_ns_ = std::llround(period_s * 1e9);
    const std::string display = p.string("display");
    if (display == "on")
      display_ = true;
    else if (display == "off")
      display_ = false;
    else if (display == "auto")
      display_ = host.realtime() && ::isatty(STDOUT_FILENO) == 1;
    else
      throw sdk::ConfigError("display: expected auto, on or off, got '" + display + "'");
    if (p.boolean("csv") && !host.out_dir().empty()) csv_path_ = claim_csv_path(host.out_dir());
    color_ = display_ && ::isatty(STDOUT_FILENO) == 1;
  }

  ~VirtualArmband() override {
    stop();
    if (!csv_path_.empty()) release_csv_path(csv_path_);
  }

  static std::span<const haptel_param_spec> params() { return kParams; }

  std::vector<haptel_haptic_site> sites() const override {
    std::vector<haptel_haptic_site> out;
    for (const char* name : kSiteNames) {
      haptel_haptic_site s{};
      s.struct_size = sizeof s;
      std::snprintf(s.name, sizeof s.name, "%s", name);
      s.n_actuators = 4;
      s.period_ns = period_ns_;
      out.push_back(s);
    }
    return out;
  }

  haptel_status start() override {
    if (running_.load()) return HAPTEL_OK;
    if (!csv_path_.empty() && csv_ == nullptr) {
      try {
        csv_ = sdk::open_output_file(csv_path_);  // a regular file: no link followed, no FIFO waited on
      } catch (const sdk::OutputFileError& e) {
        return fail(HAPTEL_E_IO, e.what());
      }
      std::fputs("t,site,m1,m2,m3,m4\n", csv_);
    }
    quit_ = false;
    running_.store(true, std::memory_order_release);
    if (csv_ != nullptr || display_) thread_ = std::thread([this] { serve(); });
    return HAPTEL_OK;
  }

  // Both armbands to zero (recorded like any frame, at the host's time), then the thread finishes the file.
  void stop() noexcept override {
    if (!running_.exchange(false, std::memory_order_acq_rel)) return;
    const int64_t t = host_.now_ns();
    for (uint32_t s = 0; s < kSites; ++s) record(s, t, {0, 0, 0, 0});
    {
      std::lock_guard lock(mutex_);
      quit_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (csv_ != nullptr) {
      std::fclose(csv_);
      csv_ = nullptr;
    }
    const uint64_t dropped = dropped_.load();
    if (dropped > 0)
      host_.warn(std::to_string(dropped) + " frame(s) could not be recorded in haptics.csv (writer fell behind)");
  }

  haptel_status write(uint32_t site, int64_t t_ns, std::span<const double> intensity) override {
    if (site >= kSites) return fail(HAPTEL_E_CONFIG, "write: site index out of range");
    if (intensity.size() != 4) return fail(HAPTEL_E_CONFIG, "write: expected 4 intensities");
    if (!running_.load(std::memory_order_acquire)) return fail(HAPTEL_E_STATE, "write: not started, or stopped");
    record(site, t_ns, {to_byte(intensity[0]), to_byte(intensity[1]), to_byte(intensity[2]), to_byte(intensity[3])});
    return HAPTEL_OK;
  }

 private:
  void record(uint32_t site, int64_t t_ns, const std::array<uint8_t, 4>& m) noexcept {
    latest_[site].store(pack(m), std::memory_order_relaxed);
    if (csv_ != nullptr && !rings_[site].push({t_ns, site, m})) dropped_.fetch_add(1, std::memory_order_relaxed);
  }

  void serve() noexcept {
    using Clock = std::chrono::steady_clock;
    std::vector<FrameRecord> batch;
    batch.reserve(2 * kRingCapacity);
    bool first_draw = true;
    std::array<uint32_t, kSites> shown{};
    Clock::time_point last_draw{};
    for (bool last_round = false; !last_round;) {
      {
        std::unique_lock lock(mutex_);
        cv_.wait_for(lock, kDrainPeriod, [this] { return quit_; });
        last_round = quit_;
      }
      if (csv_ != nullptr) drain(batch, last_round);
      if (display_) {
        const auto now = Clock::now();
        std::array<uint32_t, kSites> current{};
        for (std::size_t s = 0; s < kSites; ++s) current[s] = latest_[s].load(std::memory_order_relaxed);
        if (first_draw || last_round || (current != shown && now - last_draw >= kDisplayPeriod)) {
          draw(current, first_draw);
          first_draw = false;
          shown = current;
          last_draw = now;
        }
      }
    }
  }

  // Writes every queued frame, the two sites merged in time order.
  // Writes the frames popped so far in time order (then site order), the same rows whatever the thread
  // timing: the rings are popped one after the other while the host goes on writing, so a frame of a
  // later ring can be newer than one the earlier ring still holds. Only frames older than every site's
  // newest popped frame are written now (anything still in a ring is at least that new); the rest wait
  // for the next round, and the last round writes all.
  void drain(std::vector<FrameRecord>& pending, bool last_round) {
    FrameRecord r;
    for (std::size_t s = 0; s < kSites; ++s)
      while (rings_[s].pop(r)) {
        pending.push_back(r);
        newest_popped_[s] = r.t_ns;
      }
    int64_t cut = std::numeric_limits<int64_t>::max();
    if (!last_round)
      for (std::size_t s = 0; s < kSites; ++s) cut = std::min(cut, newest_popped_[s]);
    std::stable_sort(pending.begin(), pending.end(), [](const FrameRecord& a, const FrameRecord& b) {
      return a.t_ns != b.t_ns ? a.t_ns < b.t_ns : a.site < b.site;
    });
    std::size_t written = 0;
    for (; written < pending.size() && (last_round || pending[written].t_ns < cut); ++written) {
      const FrameRecord& f = pending[written];
      char t[32];
      if (f.t_ns >= 0)  // exact decimal seconds from the integer nanoseconds
        std::snprintf(t, sizeof t, "%lld.%09lld", static_cast<long long>(f.t_ns / 1'000'000'000),
                      static_cast<long long>(f.t_ns % 1'000'000'000));
      else
        std::snprintf(t, sizeof t, "%.9f", static_cast<double>(f.t_ns) * 1e-9);
      std::fprintf(csv_, "%s,%s,%u,%u,%u,%u\n", t, kSiteNames[f.site], unsigned{f.motors[0]}, unsigned{f.motors[1]},
                   unsigned{f.motors[2]}, unsigned{f.motors[3]});
    }
    pending.erase(pending.begin(), pending.begin() + static_cast<std::ptrdiff_t>(written));
    if (written > 0) std::fflush(csv_);
  }

  void draw(const std::array<uint32_t, kSites>& current, bool first) {
    std::string lines[kSites];
    for (std::size_t s = 0; s < kSites; ++s) lines[s] = render_site_line(kSiteNames[s], unpack(current[s]), color_);
    const std::string text = render_refresh(lines, static_cast<int>(kSites), first);
    std::size_t off = 0;
    while (off < text.size()) {
      const ssize_t n = ::write(STDOUT_FILENO, text.data() + off, text.size() - off);
      if (n <= 0) break;  // a closed or broken terminal: the display is best effort
      off += static_cast<std::size_t>(n);
    }
  }

  sdk::Host host_;
  int64_t period_ns_ = 200'000'000;
  bool display_ = false;
  bool color_ = false;
  std::string csv_path_;
  std::FILE* csv_ = nullptr;
  std::array<FrameRing<kRingCapacity>, kSites> rings_;
  // The time of the newest frame popped from each site's ring (the writer thread's); a site that never
  // had a frame holds its rows back until the last round.
  std::array<int64_t, kSites> newest_popped_{std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::min()};
  std::array<std::atomic<uint32_t>, kSites> latest_{};
  std::atomic<uint64_t> dropped_{0};
  std::atomic<bool> running_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace
}  // namespace haptel::virtual_armband

HAPTEL_EXPORT_HAPTIC(haptel::virtual_armband::VirtualArmband, "virtual_armband", "1.0.0")
