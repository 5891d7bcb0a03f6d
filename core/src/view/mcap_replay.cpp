#include "view/mcap_replay.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <thread>

namespace haptel::view {

namespace {
using Clock = std::chrono::steady_clock;
// The longest sleep between two looks at the stop flag: Ctrl-C ends a slow replay at once.
constexpr std::chrono::milliseconds kStopPoll{50};

struct Stopped {};  // thrown through read_mcap to leave it from its callback
}  // namespace

ReplayChannels replay_channels(const std::string& path, const McapFileInfo& info) {
  ReplayChannels out;
  for (const auto& [mcap_id, c] : info.channels) {
    const std::string where = path + ": channel " + std::to_string(mcap_id) + " '" + c.topic + "'";
    const auto schema = info.schemas.find(c.schema_id);
    if (c.message_encoding != "json")
      throw McapError(where + ": message encoding '" + c.message_encoding + "', the live view serves only json");
    if (schema == info.schemas.end() || schema->second.encoding != "jsonschema")
      throw McapError(where + ": expected a jsonschema schema, " +
                      (schema == info.schemas.end() ? std::string("it has none")
                                                    : "it has one of encoding '" + schema->second.encoding + "'"));
    const auto id = static_cast<uint32_t>(out.channels.size() + 1);
    out.channels.push_back({id, c.topic, schema->second.name, schema->second.data});
    out.id_of[mcap_id] = id;
  }
  return out;
}

namespace {

struct HeldMessage {
  uint64_t log_time_ns;
  uint16_t channel_id;
  std::string topic, data;
};

// The file's messages in log-time order (file order among equal times), or nullopt when the file is too
// large to hold: a --fast run's camera frames are written after view frames of later times.
std::optional<std::vector<HeldMessage>> messages_in_time_order(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kSortedReplayBytes) return std::nullopt;
  std::vector<HeldMessage> held;
  read_mcap(path, [&](const McapChannel& c, const McapMessage& m) {
    held.push_back({m.log_time_ns, c.id, c.topic, std::string(m.data)});
  });
  std::stable_sort(held.begin(), held.end(),
                   [](const HeldMessage& a, const HeldMessage& b) { return a.log_time_ns < b.log_time_ns; });
  return held;
}

}  // namespace

uint64_t replay_mcap(const std::string& path, const ReplayChannels& channels, Sink& sink, const ReplayPacing& pacing) {
  uint64_t published = 0, first_log_ns = 0;
  Clock::time_point start;
  const auto wait_until = [&](Clock::time_point due) {
    while (Clock::now() < due) {
      if (pacing.stop()) throw Stopped{};
      std::this_thread::sleep_until(std::min(due, Clock::now() + kStopPoll));
    }
  };
  const auto publish = [&](uint16_t channel_id, const std::string& topic, uint64_t log_time_ns, std::string_view data) {
    if (pacing.stop()) throw Stopped{};
    if (published == 0) {
      first_log_ns = log_time_ns;
      start = Clock::now();
    }
    // A message stamped before the first (out of order in a file replayed as written) is due at once.
    if (pacing.rate > 0 && log_time_ns > first_log_ns)
      wait_until(start + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(1e-9 * double(log_time_ns - first_log_ns) / pacing.rate)));
    const auto id = channels.id_of.find(channel_id);
    if (id == channels.id_of.end())
      throw McapError(path + ": channel " + std::to_string(channel_id) + " '" + topic +
                      "' was not in the file when it was first read (was it rewritten?)");
    pacing.before_publish(data.size());
    sink.publish(id->second, log_time_ns, data);
    ++published;
  };
  try {
    if (const auto held = messages_in_time_order(path)) {
      for (const HeldMessage& m : *held) publish(m.channel_id, m.topic, m.log_time_ns, m.data);
    } else {
      read_mcap(path,
                [&](const McapChannel& c, const McapMessage& m) { publish(c.id, c.topic, m.log_time_ns, m.data); });
    }
  } catch (const Stopped&) {
  }
  return published;
}

}  // namespace haptel::view
