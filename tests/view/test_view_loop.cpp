// The view channels of a real trial (run_trial with the fake backend and the loop's fixture plug-ins, real
// .so files): every sink gets every channel once per published cycle, stamped with the log's t, at its
// decimation; the loop thread allocates nothing per cycle with the recorder and a sink on; and with the
// view thread held up the ring drops frames (counted) instead of making a realtime loop wait; a camera's
// frames reach the sinks, all of them in a fast run, stamped with the time they show.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "alloc_counter.hpp"
#include "log/log_reader.hpp"
#include "loop/runtime.hpp"
#include "view/mcap_reader.hpp"
#include "view/publisher.hpp"

namespace fs = std::filesystem;
using namespace haptel;

namespace {

// What a sink received, shared with the test (the sink itself is owned by the trial).
struct Received {
  std::vector<view::Channel> channels;
  std::vector<std::tuple<uint32_t, uint64_t, std::string>> messages;
  bool closed = false;
};

class RecordingSink final : public view::Sink {
 public:
  explicit RecordingSink(std::shared_ptr<Received> out) : out_(std::move(out)) {}
  void advertise(const std::vector<view::Channel>& channels) override { out_->channels = channels; }
  void publish(uint32_t id, uint64_t t_ns, std::string_view json) override {
    out_->messages.emplace_back(id, t_ns, std::string(json));
  }
  void close() override { out_->closed = true; }

 private:
  std::shared_ptr<Received> out_;
};

class ViewLoop : public ::testing::Test {
 protected:
  void SetUp() override {
    setenv("HAPTEL_PLUGIN_PATH", (std::string(HAPTEL_LOOP_FIXTURE_DIR) + ":" + HAPTEL_BUILD_PLUGIN_DIR).c_str(), 1);
    dir_ = fs::temp_directory_path() / ("haptel_view_loop_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    loop::stop_requested().store(false);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string config(const std::string& rest = "") {
    const fs::path cfg = dir_ / "trial.yaml";
    // clutched motion with a wrench on the sensor, so every stage does real work
    std::ofstream(cfg) << "backend: {plugin: fake, wrench_S: [12, -3, 4, 0.1, 0, 0], wrench_start_s: 0.5}\n"
                       << "input: {plugin: scripted_input, clutch_on_s: 0.05}\n"
                       << "haptics:\n  - plugin: capture_haptic\n    file: " << (dir_ / "frames.csv").string() << "\n"
                       << "robot: {urdf: " << HAPTEL_URDF << "}\n"
                       << rest;
    return cfg.string();
  }

  loop::RunOptions options(const std::string& cfg, uint64_t cycles) {
    loop::RunOptions o;
    o.config_path = cfg;
    o.out_dir = (dir_ / "out").string();
    o.max_cycles = cycles;
    return o;
  }

  static loop::ViewSinkFactory sink(std::shared_ptr<Received> received, double rate_hz = 0) {
    return {"test", [received] { return std::make_unique<RecordingSink>(received); }, rate_hz};
  }

  fs::path dir_;
};

TEST_F(ViewLoop, EverySinkGetsEveryChannelOfEveryPublishedCycleStampedWithTheLogsTime) {
  auto every = std::make_shared<Received>();
  auto decimated = std::make_shared<Received>();
  loop::RunOptions o = options(config("run: {log_every: 2}\n"), 300);
  o.view_sinks = {sink(every), sink(decimated, 25)};  // 25 Hz of an 8 ms loop: every 5th cycle
  o.mcap_path = (dir_ / "trial.mcap").string();
  log::TrialSummary s;
  std::string error;
  ASSERT_EQ(loop::run_trial(o, s, error), 0) << error;
  EXPECT_TRUE(every->closed);
  ASSERT_EQ(every->channels.size(), static_cast<std::size_t>(view::kLastChannel));
  const std::size_t n_channels = every->channels.size();
  EXPECT_EQ(every->messages.size(), 300 * n_channels);
  EXPECT_EQ(decimated->messages.size(), 60 * n_channels);
  // Frame k of the first sink: channels in order, all stamped k * 8 ms.
  for (std::size_t i = 0; i < every->messages.size(); ++i) {
    const auto& [id, t_ns, json] = every->messages[i];
    ASSERT_EQ(id, every->channels[i % n_channels].id);
    ASSERT_EQ(t_ns, (i / n_channels) * 8'000'000u);
  }
  // The recording: at the log's rate (every 2nd cycle), its /tf at each row's t and q.
  ASSERT_TRUE(s.view);
  EXPECT_EQ(s.view->frames, 300u);
  EXPECT_EQ(s.view->dropped_frames, 0u);  // a fast run waits for its recorder
  ASSERT_EQ(s.view->sinks.size(), 3u);
  EXPECT_EQ(s.view->sinks[1].every_cycles, 5u);
  EXPECT_EQ(s.view->sinks[2].name, "mcap");
  EXPECT_EQ(s.view->sinks[2].every_cycles, 2u);
  const log::LogTable log = log::read_log_csv((dir_ / "out" / "log.csv").string());
  ASSERT_EQ(log.rows(), 150u);
  std::vector<uint64_t> tf_times;
  const auto info = view::read_mcap(*o.mcap_path, [&](const view::McapChannel& c, const view::McapMessage& m) {
    if (c.topic == "/tf") tf_times.push_back(m.log_time_ns);
  });
  EXPECT_TRUE(info.complete) << info.cut;
  ASSERT_EQ(tf_times.size(), log.rows());
  for (std::size_t r = 0; r < log.rows(); ++r)
    ASSERT_NEAR(static_cast<double>(tf_times[r]) * 1e-9, log.column("t")[r], 1e-9) << r;
  for (const auto& [topic, n] : s.view->sinks[2].channels) EXPECT_EQ(n, 150u) << topic;
}

TEST_F(ViewLoop, NoAllocationOnTheLoopThreadPerCycleWithTheViewOn) {
  auto received = std::make_shared<Received>();
  loop::RunOptions o = options(config(), 400);
  o.view_sinks = {sink(received)};
  o.mcap_path = (dir_ / "trial.mcap").string();
  long long at_20 = -1, at_end = -1;
  o.on_cycle = [&](const loop::CycleView& v) {
    if (v.cycle == 20) at_20 = haptel_test::allocations_this_thread();
    if (v.cycle == 399) at_end = haptel_test::allocations_this_thread();
  };
  log::TrialSummary s;
  std::string error;
  ASSERT_EQ(loop::run_trial(o, s, error), 0) << error;
  ASSERT_GT(at_20, 100) << "the counter must see the setup's allocations, else it counts nothing";
  EXPECT_EQ(at_end - at_20, 0) << "allocations on the loop thread in 379 cycles";
  EXPECT_EQ(received->messages.size(), 400u * view::kLastChannel);
}

// A sink that holds the view thread in its first publish() until released.
class GateSink final : public view::Sink {
 public:
  void advertise(const std::vector<view::Channel>&) override {}
  void publish(uint32_t, uint64_t, std::string_view) override {
    std::unique_lock lock(m_);
    ++messages_;
    entered_ = true;
    cv_.notify_all();
    cv_.wait(lock, [&] { return open_; });
  }
  void wait_entered() {
    std::unique_lock lock(m_);
    cv_.wait(lock, [&] { return entered_; });
  }
  void open() {
    std::lock_guard lock(m_);
    open_ = true;
    cv_.notify_all();
  }
  uint64_t messages() {
    std::lock_guard lock(m_);
    return messages_;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool entered_ = false, open_ = false;
  uint64_t messages_ = 0;
};

TEST(ViewPublisher, AFullRingDropsFramesUnderTheDropPolicyAndCountsThem) {
  model::ModelSpec spec;
  spec.urdf_path = HAPTEL_URDF;
  const model::RobotModel model(spec);
  auto gate = std::make_unique<GateSink>();
  GateSink* g = gate.get();
  std::vector<view::SinkSlot> sinks;
  sinks.push_back({"gate", "", std::move(gate), 1});
  constexpr std::size_t kCapacity = 4;
  view::Publisher p(std::make_unique<view::Encoder>(model, scene::empty_scene()), std::move(sinks),
                    view::Publisher::Policy::Drop, kCapacity);
  auto push = [&](uint64_t cycle) {
    view::Frame* f = p.begin();
    if (f == nullptr) return false;
    f->cycle = cycle;
    f->row.clear();
    f->row.put(log::col::q, model::Vector6::Zero(), 6);
    p.commit();
    return true;
  };
  ASSERT_TRUE(push(0));
  g->wait_entered();  // the view thread holds frame 0: its slot is still taken
  int accepted = 1;
  for (uint64_t k = 1; k < 100; ++k) accepted += push(k) ? 1 : 0;
  EXPECT_EQ(accepted, static_cast<int>(kCapacity));
  EXPECT_EQ(p.dropped_frames(), 100u - kCapacity);
  g->open();
  p.close();
  EXPECT_EQ(p.frames(), kCapacity);
  EXPECT_EQ(g->messages(), kCapacity * view::kLastChannel);
  EXPECT_EQ(p.counts().at(0).per_channel.at("/tf"), kCapacity);
}

// A camera's frames as a camera thread hands them over (`frames` of 8x6 pixels, one per 100 ms of trial
// time, each filled with its index).
void put_frames(view::ImageQueue& queue, int frames) {
  std::vector<uint8_t> rgb(8 * 6 * 3);
  for (int k = 0; k < frames; ++k) {
    std::fill(rgb.begin(), rgb.end(), static_cast<uint8_t>(k));
    queue.put(int64_t{k} * 100'000'000, 8, 6, 8 * 3, rgb.data());
  }
}

TEST(ImageQueue, AFullQueueUnderTheDropPolicyDropsTheOldestAndCountsThem) {
  view::ImageQueue queue(view::ImageQueue::Policy::Drop, 3);
  put_frames(queue, 5);
  EXPECT_TRUE(queue.empty()) << "frames before the camera is announced are not the view's";
  queue.announce("camera");
  put_frames(queue, 10);
  EXPECT_EQ(queue.dropped(), 7u);
  view::Image image;
  for (int k = 7; k < 10; ++k) {
    ASSERT_TRUE(queue.take(image));
    EXPECT_EQ(image.t_ns, int64_t{k} * 100'000'000);
    ASSERT_EQ(image.rgb.size(), 8u * 6u * 3u);
    EXPECT_EQ(image.rgb.front(), k);
    EXPECT_EQ(image.rgb.back(), k);
  }
  EXPECT_FALSE(queue.take(image));
}

TEST(ImageQueue, APutWaitingOnAFullQueueUnderTheWaitPolicyReturnsAtClose) {
  view::ImageQueue queue(view::ImageQueue::Policy::Wait, 2);
  queue.announce("camera");
  std::atomic<bool> returned{false};
  std::thread camera([&] {
    put_frames(queue, 3);  // the third finds the queue full and waits for room
    returned.store(true);
  });
  while (queue.size() < 2) std::this_thread::yield();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_FALSE(returned.load()) << "the third put() did not wait";
  queue.close();
  camera.join();
  EXPECT_EQ(queue.size(), 2u) << "a put() woken by close() adds nothing";
  EXPECT_EQ(queue.dropped(), 0u);
}

TEST(ViewPublisher, EveryCameraFrameOfAFastRunIsPublishedStampedWithTheTimeItShows) {
  model::ModelSpec spec;
  spec.urdf_path = HAPTEL_URDF;
  const model::RobotModel model(spec);
  auto received = std::make_shared<Received>();
  std::vector<view::SinkSlot> sinks;
  sinks.push_back({"test", "", std::make_unique<RecordingSink>(received), 1});
  auto images = std::make_shared<view::ImageQueue>(view::ImageQueue::Policy::Wait, 4);
  images->announce("camera");
  view::Publisher p(std::make_unique<view::Encoder>(model, scene::empty_scene()), std::move(sinks),
                    view::Publisher::Policy::Wait, 8, images);
  constexpr int kFrames = 50;  // far more than the queue holds: the camera thread waits for the view
  std::thread camera([&] { put_frames(*images, kFrames); });
  camera.join();
  p.close();
  ASSERT_FALSE(received->channels.empty());
  EXPECT_EQ(received->channels.back().topic, "/camera");
  std::vector<uint64_t> times;
  for (const auto& [id, t_ns, json] : received->messages)
    if (id == received->channels.back().id) times.push_back(t_ns);
  ASSERT_EQ(times.size(), static_cast<std::size_t>(kFrames));
  for (int k = 0; k < kFrames; ++k) EXPECT_EQ(times[static_cast<std::size_t>(k)], uint64_t(k) * 100'000'000u);
  EXPECT_EQ(p.dropped_images(), 0u);
  EXPECT_EQ(p.counts().at(0).per_channel.at("/camera"), static_cast<uint64_t>(kFrames));
}

}  // namespace
