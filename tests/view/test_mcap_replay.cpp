// A recording replayed into a sink (view/mcap_replay.hpp): the channels advertised as recorded, every
// message published in log-time order (also when written out of it) with its log time and bytes, a stop request
// honoured, and the channels the live view cannot serve (not JSON, no JSON Schema) refused naming the file and the
// channel.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "view/mcap_replay.hpp"
#include "view/mcap_writer.hpp"

namespace haptel::view {
namespace {
namespace fs = std::filesystem;

struct Published {
  uint32_t channel;
  uint64_t t_ns;
  std::string json;
};

class CaptureSink final : public Sink {
 public:
  void advertise(const std::vector<Channel>&) override {}
  void publish(uint32_t channel_id, uint64_t log_time_ns, std::string_view json) override {
    got.push_back({channel_id, log_time_ns, std::string(json)});
  }
  std::vector<Published> got;
};

const std::vector<Channel> kChannels = {{1, "/tf", "foxglove.FrameTransforms", R"({"type":"object"})"},
                                        {2, "/armbands", "haptel.Armbands", R"({"type":"object","title":"a"})"}};

class McapReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = fs::temp_directory_path() / ("haptel_replay_" + std::to_string(::getpid()) + ".mcap");
    McapWriter w(path_.string(), McapWriter::Options{512, 1e9, 3});  // small chunks: several of them
    w.advertise(kChannels);
    for (uint64_t i = 0; i < 40; ++i) {
      const uint32_t channel = 1 + static_cast<uint32_t>(i % 2);
      sent_.push_back({channel, 1000000 * (i / 2), "{\"i\":" + std::to_string(i) + "}"});
      w.publish(channel, sent_.back().t_ns, sent_.back().json);
    }
    w.close();
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
  std::vector<Published> sent_;
};

TEST_F(McapReplay, ChannelsAreAdvertisedAsRecordedAndEveryMessageIsPublishedInOrder) {
  const McapFileInfo info = read_mcap(path_.string());
  const ReplayChannels channels = replay_channels(path_.string(), info);
  ASSERT_EQ(channels.channels.size(), kChannels.size());
  for (const Channel& c : channels.channels) {
    const auto recorded =
        std::find_if(kChannels.begin(), kChannels.end(), [&](const Channel& k) { return k.topic == c.topic; });
    ASSERT_NE(recorded, kChannels.end()) << c.topic;
    EXPECT_EQ(c.schema_name, recorded->schema_name);
    EXPECT_EQ(c.schema_json, recorded->schema_json);
  }
  CaptureSink sink;
  ReplayPacing pacing;
  pacing.rate = 0;
  EXPECT_EQ(replay_mcap(path_.string(), channels, sink, pacing), sent_.size());
  ASSERT_EQ(sink.got.size(), sent_.size());
  for (size_t i = 0; i < sent_.size(); ++i) {
    const Channel& c = channels.channels.at(sink.got[i].channel - 1);
    EXPECT_EQ(c.topic, kChannels.at(sent_[i].channel - 1).topic) << i;
    EXPECT_EQ(sink.got[i].t_ns, sent_[i].t_ns) << i;
    EXPECT_EQ(sink.got[i].json, sent_[i].json) << i;
  }
}

TEST_F(McapReplay, AStopRequestEndsAWaitForTheNextMessage) {
  const ReplayChannels channels = replay_channels(path_.string(), read_mcap(path_.string()));
  CaptureSink sink;
  ReplayPacing pacing;
  pacing.rate = 1e-6;  // the third message (t = 1 ms) is due in about 1000 s
  // False when the third message comes up, true at the next poll: inside the wait for it.
  int polls_after_two = 0;
  pacing.stop = [&] { return sink.got.size() == 2 && ++polls_after_two > 1; };
  EXPECT_EQ(replay_mcap(path_.string(), channels, sink, pacing), 2u);  // /tf and /armbands of t = 0
  EXPECT_EQ(polls_after_two, 2);
}

// A --fast run's camera frames are written after view frames of later times: the replay puts them back.
TEST(McapReplayOrder, MessagesWrittenOutOfLogTimeOrderAreReplayedInIt) {
  const fs::path path = fs::temp_directory_path() / ("haptel_replay_order_" + std::to_string(::getpid()) + ".mcap");
  McapWriter w(path.string(), McapWriter::Options{256, 1e9, 3});
  w.advertise(kChannels);
  for (uint64_t i = 0; i < 20; ++i) w.publish(1, 1000000 * i, "{\"tf\":" + std::to_string(i) + "}");
  for (uint64_t i = 0; i < 20; i += 5) w.publish(2, 1000000 * i + 500000, "{\"late\":" + std::to_string(i) + "}");
  w.close();
  const McapFileInfo info = read_mcap(path.string());
  EXPECT_EQ(info.first_log_time_ns, 0u);
  EXPECT_EQ(info.last_log_time_ns, 19000000u) << "the span, not the last message's time";
  CaptureSink sink;
  ReplayPacing pacing;
  pacing.rate = 0;
  EXPECT_EQ(replay_mcap(path.string(), replay_channels(path.string(), info), sink, pacing), 24u);
  ASSERT_EQ(sink.got.size(), 24u);
  for (size_t i = 1; i < sink.got.size(); ++i) EXPECT_LE(sink.got[i - 1].t_ns, sink.got[i].t_ns) << i;
  EXPECT_EQ(sink.got[1].json, "{\"late\":0}") << "between the view frames of 0 and 1 ms";
  fs::remove(path);
}

TEST(McapReplayChannels, ChannelsTheViewCannotServeAreRefusedNamingFileAndChannel) {
  McapFileInfo info;
  info.schemas[1] = {1, "pkg.Msg", "protobuf", "..."};
  info.channels[3] = {3, 1, "/points", "json"};
  try {
    replay_channels("rec.mcap", info);
    FAIL() << "a protobuf schema was accepted";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("rec.mcap: channel 3 '/points': expected a jsonschema schema"),
              std::string::npos)
        << e.what();
  }
  info.channels[3] = {3, 0, "/points", "json"};
  EXPECT_THROW(replay_channels("rec.mcap", info), McapError);  // no schema at all
  info.schemas[1].encoding = "jsonschema";
  info.channels[3] = {3, 1, "/points", "cdr"};
  try {
    replay_channels("rec.mcap", info);
    FAIL() << "cdr messages were accepted";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("message encoding 'cdr'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace haptel::view
