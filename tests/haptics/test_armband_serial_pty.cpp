// The armband_serial plug-in as the runtime uses it: the real .so through dlopen and the C vtable,
// writing to real pseudo-terminals. Expected packets were computed independently (see
// test_armband_wire_format.cpp for the CRC vectors).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>

#include "plugin_harness.hpp"
#include "pty_pair.hpp"
#include "wire_format.h"

namespace {

namespace fs = std::filesystem;
using haptel::test::Bytes;
using haptel::test::PtyPair;
using haptel_test::HapticInstance;
using haptel_test::HapticLibrary;
using haptel_test::TestHost;
using namespace std::chrono_literals;

const HapticLibrary& library() {
  static const HapticLibrary lib(HAPTEL_ARMBAND_SERIAL_SO);
  return lib;
}

Bytes framed(uint8_t seq, std::array<uint8_t, 4> m, uint8_t crc) {
  return Bytes{0xA5, seq, m[0], m[1], m[2], m[3], crc};
}

// Ends the process with a message if a call that must never block has not returned in time. It is a
// hang detector with a wide margin, not a speed assertion.
class Watchdog {
 public:
  Watchdog(std::chrono::seconds limit, const char* what)
      : thread_([this, limit, what] {
          std::unique_lock lock(m_);
          if (!cv_.wait_for(lock, limit, [this] { return done_; })) {
            std::fprintf(stderr, "WATCHDOG: %s did not return within %lld s\n", what,
                         static_cast<long long>(limit.count()));
            std::_Exit(3);
          }
        }) {}
  ~Watchdog() {
    {
      std::lock_guard lock(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
  std::thread thread_;
};

// Fills the line to the brim from a second descriptor on the slave (big chunks, then single bytes until
// the kernel refuses even one), as a far end that stopped reading would. Returns the bytes queued.
std::size_t fill_line(const std::string& slave_path) {
  const int filler = ::open(slave_path.c_str(), O_WRONLY | O_NOCTTY | O_NONBLOCK);
  if (filler < 0) return 0;
  std::size_t filled = 0;
  const Bytes zeros(4096, 0x00);
  // The kernel moves data from the pty's write side to the read side in a work queue, so room can
  // reappear shortly after EAGAIN: keep topping up until several rounds in a row add nothing.
  for (int quiet_rounds = 0; quiet_rounds < 5;) {
    std::size_t added = 0;
    for (std::size_t chunk : {zeros.size(), std::size_t{1}}) {
      for (;;) {
        const ssize_t n = ::write(filler, zeros.data(), chunk);
        if (n <= 0) break;
        added += static_cast<std::size_t>(n);
      }
    }
    filled += added;
    quiet_rounds = added == 0 ? quiet_rounds + 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::close(filler);
  return filled;
}

TEST(ArmbandSerial, DescriptorDeclaresTheDocumentedParameters) {
  const auto& d = library().descriptor();
  EXPECT_STREQ(d.name, "armband_serial");
  EXPECT_EQ(d.kind, HAPTEL_KIND_HAPTIC);
  EXPECT_STREQ(library().default_of("format"), "framed");
  EXPECT_STREQ(library().default_of("baud"), "115200");
  EXPECT_STREQ(library().default_of("period_s"), "0.2");
  EXPECT_STREQ(library().default_of("forearm_port"), "");
  EXPECT_STREQ(library().default_of("upper_arm_port"), "");
}

TEST(ArmbandSerial, BadParametersAreRefusedWithTheFieldAndTheExpectation) {
  TestHost host;
  struct Case {
    std::map<std::string, std::string> params;
    std::string needle;
  };
  const Case cases[] = {
      {{}, "forearm_port, upper_arm_port: expected at least one"},
      {{{"forearm_port", "/dev/null"}, {"format", "raw"}}, "format: expected 'paper' or 'framed', got 'raw'"},
      {{{"forearm_port", "/dev/null"}, {"period_s", "0.005"}}, "period_s: expected"},
      {{{"forearm_port", "/dev/null"}, {"period_s", "0.5"}}, "period_s: expected"},
      {{{"forearm_port", "/dev/null"}, {"baud", "12345"}}, "baud: expected a standard rate"},
      {{{"forearm_port", "/dev/null"}, {"reconnect_max_s", "0"}}, "reconnect_max_s: expected"},
  };
  for (const auto& c : cases) {
    HapticInstance dut(library(), host, c.params);
    EXPECT_EQ(dut.create_status(), HAPTEL_E_CONFIG);
    EXPECT_NE(dut.create_error().find(c.needle), std::string::npos) << dut.create_error();
  }
}

TEST(ArmbandSerial, SitesFollowTheConfiguredPortsAndPeriod) {
  TestHost host;
  {
    HapticInstance dut(library(), host, {{"upper_arm_port", "/dev/null"}, {"period_s", "0.05"}});
    ASSERT_TRUE(dut.ok()) << dut.create_error();
    const auto sites = dut.sites();
    ASSERT_EQ(sites.size(), 1u);
    EXPECT_STREQ(sites[0].name, "upper_arm");
    EXPECT_EQ(sites[0].n_actuators, 4u);
    EXPECT_EQ(sites[0].period_ns, 50'000'000);
  }
  {
    HapticInstance dut(library(), host, {{"forearm_port", "/dev/null"}, {"upper_arm_port", "/dev/null"}});
    ASSERT_TRUE(dut.ok()) << dut.create_error();
    const auto sites = dut.sites();
    ASSERT_EQ(sites.size(), 2u);
    EXPECT_STREQ(sites[0].name, "forearm");
    EXPECT_STREQ(sites[1].name, "upper_arm");
    EXPECT_EQ(sites[0].period_ns, 200'000'000);  // the paper's 200 ms
  }
}

TEST(ArmbandSerial, FramedBytesOnTheWireAndZeroPacketAtStop) {
  TestHost host;
  PtyPair fa, ua;
  HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}, {"upper_arm_port", ua.slave_path()}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK);

  ASSERT_EQ(dut.write(0, 0, {1.0, 0.5, 0.25, 0.0}), HAPTEL_OK) << dut.last_error();
  EXPECT_EQ(fa.read_exact(7), framed(0x00, {0xFF, 0x80, 0x40, 0x00}, 0xDB));
  ASSERT_EQ(dut.write(0, 200'000'000, {1.0, 0.5, 0.25, 0.0}), HAPTEL_OK);
  EXPECT_EQ(fa.read_exact(7), framed(0x01, {0xFF, 0x80, 0x40, 0x00}, 0xB9));  // seq counts per port

  // Bytes a cooked tty would rewrite (LF -> CR LF, XON/XOFF): raw mode must pass them unchanged.
  ASSERT_EQ(dut.write(1, 0, {10 / 255.0, 13 / 255.0, 17 / 255.0, 19 / 255.0}), HAPTEL_OK);
  EXPECT_EQ(ua.read_exact(7), framed(0x00, {0x0A, 0x0D, 0x11, 0x13}, 0x6C));

  dut.stop();
  EXPECT_EQ(fa.read_exact(7), framed(0x02, {0, 0, 0, 0}, 0x9E));
  EXPECT_EQ(ua.read_exact(7), framed(0x01, {0, 0, 0, 0}, 0x38));
  // Nothing after the zero packet, and write() after stop is refused instead of restarting a motor.
  EXPECT_EQ(dut.write(0, 400'000'000, {1, 1, 1, 1}), HAPTEL_E_STATE);
  dut.stop();  // idempotent
  EXPECT_TRUE(fa.read_available().empty());
  EXPECT_TRUE(ua.read_available().empty());
}

TEST(ArmbandSerial, PaperFormatIsExactlyFourBytesPerPacket) {
  TestHost host;
  PtyPair fa;
  HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}, {"format", "paper"}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK);
  ASSERT_EQ(dut.write(0, 0, {1.0, 0.5, 0.25, 0.0}), HAPTEL_OK);
  EXPECT_EQ(fa.read_exact(4), (Bytes{0xFF, 0x80, 0x40, 0x00}));
  // Clamping and NaN as the runtime could hand them over: NaN must mean off, never full.
  ASSERT_EQ(dut.write(0, 1, {1.7, -0.2, std::nan(""), 10 / 255.0}), HAPTEL_OK);
  EXPECT_EQ(fa.read_exact(4), (Bytes{0xFF, 0x00, 0x00, 0x0A}));
  dut.stop();
  EXPECT_EQ(fa.read_exact(4), (Bytes{0, 0, 0, 0}));
  EXPECT_TRUE(fa.read_available().empty());
}

TEST(ArmbandSerial, DestroyWithoutStopStillSendsTheZeroPacket) {
  TestHost host;
  PtyPair fa;
  {
    HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}, {"format", "paper"}});
    ASSERT_EQ(dut.start(), HAPTEL_OK);
    ASSERT_EQ(dut.write(0, 0, {0.2, 0.2, 0.2, 0.2}), HAPTEL_OK);
    EXPECT_EQ(fa.read_exact(4), (Bytes{51, 51, 51, 51}));
  }  // destroy()
  EXPECT_EQ(fa.read_exact(4), (Bytes{0, 0, 0, 0}));
}

TEST(ArmbandSerial, WriteOutsideStartStopAndBadArgumentsAreRefused) {
  TestHost host;
  PtyPair fa;
  HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}});
  EXPECT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_E_STATE);
  ASSERT_EQ(dut.start(), HAPTEL_OK);
  EXPECT_EQ(dut.write(1, 0, {1, 1, 1, 1}), HAPTEL_E_CONFIG);  // only one site configured
  EXPECT_EQ(dut.write(0, 0, {1, 1, 1}), HAPTEL_E_CONFIG);
  EXPECT_NE(dut.last_error().find("expected 4 intensities"), std::string::npos);
  dut.stop();
  // The only packet on the wire is the stop's zero packet.
  EXPECT_EQ(fa.read_exact(7), framed(0x00, {0, 0, 0, 0}, 0x5A));
  EXPECT_TRUE(fa.read_available().empty());
}

// The far end disappears (a Bluetooth drop: the rfcomm tty hangs up and its node goes away) and comes back
// as a new device node at the same path. The port path is a symlink that the test removes and re-points
// to a fresh pty.
TEST(ArmbandSerial, RecoversWhenThePortDisappearsAndComesBack) {
  TestHost host;
  const fs::path dir = fs::temp_directory_path() / ("haptel_armband_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path link = dir / "rfcomm0";
  auto first = std::make_unique<PtyPair>();
  fs::create_symlink(first->slave_path(), link);

  HapticInstance dut(library(), host, {{"forearm_port", link.string()}, {"reconnect_max_s", "0.05"}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK);
  ASSERT_EQ(dut.write(0, 0, {0.2, 0.2, 0.2, 0.2}), HAPTEL_OK);
  EXPECT_EQ(first->read_exact(7), framed(0x00, {51, 51, 51, 51}, 0xCA));

  // Drop: the path goes away and the pty with it (path first, so a retry can never reach a pts number
  // the kernel has already handed to someone else).
  fs::remove(link);
  first->close_all();
  const auto guard = std::chrono::steady_clock::now() + 5s;
  while (host.count(HAPTEL_LOG_WARN, "lost") == 0 && std::chrono::steady_clock::now() < guard)
    std::this_thread::sleep_for(1ms);
  ASSERT_EQ(host.count(HAPTEL_LOG_WARN, "lost " + link.string()), 1) << host.dump();

  // The run goes on: writes keep succeeding while the port is gone, and retries stay silent.
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(dut.write(0, i, {0.4, 0.0, 0.0, 0.0}), HAPTEL_OK);
    std::this_thread::sleep_for(10ms);  // lets several reopen attempts fail
  }
  EXPECT_EQ(host.count(HAPTEL_LOG_WARN, ""), 1) << host.dump();

  // Back, as a new device at the same path: the newest frame arrives at once, seq continues.
  PtyPair second;
  fs::create_symlink(second.slave_path(), link);
  EXPECT_EQ(second.read_exact(7), framed(0x01, {102, 0, 0, 0}, 0x19));
  ASSERT_EQ(dut.write(0, 99, {0.0, 0.0, 0.0, 1.0}), HAPTEL_OK);
  EXPECT_EQ(second.read_exact(7), framed(0x02, {0, 0, 0, 255}, 0x6D));
  EXPECT_EQ(host.count(HAPTEL_LOG_INFO, "is back"), 1) << host.dump();
  dut.stop();
  EXPECT_EQ(second.read_exact(7), framed(0x03, {0, 0, 0, 0}, 0xFC));
  fs::remove_all(dir);
}

// The far end stops reading (a stalled Bluetooth link): the pty's buffer is filled to the brim, so the
// plug-in's writes hit EAGAIN. write() must keep returning at once; only the newest frame matters.
TEST(ArmbandSerial, WriteNeverBlocksWhenTheFarEndDoesNotRead) {
  TestHost host;
  PtyPair fa;
  HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}});
  ASSERT_TRUE(dut.ok()) << dut.create_error();
  ASSERT_EQ(dut.start(), HAPTEL_OK);

  // The port is open once a first packet came through.
  ASSERT_EQ(dut.write(0, 0, {0, 0, 0, 0}), HAPTEL_OK);
  ASSERT_EQ(fa.read_exact(7), framed(0x00, {0, 0, 0, 0}, 0x5A));
  const std::size_t filled = fill_line(fa.slave_path());
  ASSERT_GT(filled, 0u);

  {
    Watchdog dog(20s, "armband_serial write() with a stalled far end");
    for (int i = 1; i <= 5000; ++i) {
      const double x = (i % 255) / 255.0;
      ASSERT_EQ(dut.write(0, i, {x, x, x, x}), HAPTEL_OK);
    }
    ASSERT_EQ(dut.write(0, 5001, {0.0, 1.0, 0.0, 1.0}), HAPTEL_OK);  // the frame that must win
  }

  // Drain: first the filler, then at most the packet that was in flight, then the newest frame.
  Bytes stream;
  const auto guard = std::chrono::steady_clock::now() + 10s;
  auto ends_with_newest = [&] {
    return stream.size() >= filled + 7 && stream[stream.size() - 7] == 0xA5 && stream[stream.size() - 5] == 0 &&
           stream[stream.size() - 4] == 255 && stream[stream.size() - 3] == 0 && stream[stream.size() - 2] == 255;
  };
  while (!ends_with_newest() && std::chrono::steady_clock::now() < guard) {
    const Bytes got = fa.read_exact(1, 50ms);
    stream.insert(stream.end(), got.begin(), got.end());
    const Bytes more = fa.read_available();
    stream.insert(stream.end(), more.begin(), more.end());
  }
  ASSERT_TRUE(ends_with_newest()) << "stream of " << stream.size() << " bytes, filler " << filled;
  for (std::size_t i = 0; i < filled; ++i) ASSERT_EQ(stream[i], 0x00) << "filler byte " << i;
  const std::size_t packet_bytes = stream.size() - filled;
  ASSERT_EQ(packet_bytes % 7, 0u);
  EXPECT_LE(packet_bytes / 7, 2u) << "superseded frames must not be queued";
  for (std::size_t off = filled; off < stream.size(); off += 7)
    EXPECT_EQ(haptel_armband_framed_valid(stream.data() + off), 1) << "packet at " << off;

  dut.stop();
  const Bytes zero = fa.read_exact(7);
  ASSERT_EQ(zero.size(), 7u);
  EXPECT_EQ(zero[0], 0xA5);
  EXPECT_EQ(zero[1], static_cast<uint8_t>(stream[stream.size() - 6] + 1));
  EXPECT_EQ(haptel_armband_framed_valid(zero.data()), 1);
  EXPECT_EQ((Bytes(zero.begin() + 2, zero.begin() + 6)), (Bytes{0, 0, 0, 0}));
}

// The far end never reads even at stop: stop() still returns (bounded flush) and says so once.
TEST(ArmbandSerial, StopReturnsAndWarnsWhenTheZeroPacketCannotBeDelivered) {
  TestHost host;
  PtyPair fa;
  HapticInstance dut(library(), host, {{"forearm_port", fa.slave_path()}});
  ASSERT_EQ(dut.start(), HAPTEL_OK);
  ASSERT_EQ(dut.write(0, 0, {0, 0, 0, 0}), HAPTEL_OK);
  ASSERT_EQ(fa.read_exact(7), framed(0x00, {0, 0, 0, 0}, 0x5A));
  ASSERT_GT(fill_line(fa.slave_path()), 0u);
  ASSERT_EQ(dut.write(0, 0, {1, 1, 1, 1}), HAPTEL_OK);
  {
    Watchdog dog(20s, "armband_serial stop() with a stalled far end");
    dut.stop();
  }
  EXPECT_EQ(host.count(HAPTEL_LOG_WARN, "could not deliver the all-zero packet"), 1) << host.dump();
}

}  // namespace
