// A recording replayed into a view sink: the MCAP file's channels advertised as recorded (topic, schema
// name, schema JSON) and each message published at its recorded log time, paced by the wall clock. Used
// by `haptel view FILE.mcap` with the live view server, whose page then shows the recording as it showed
// the trial.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "view/mcap_reader.hpp"
#include "view/sink.hpp"

namespace haptel::view {

struct ReplayChannels {
  std::vector<Channel> channels;       // ids from 1, in the recording's channel id order
  std::map<uint16_t, uint32_t> id_of;  // MCAP channel id -> view channel id
};

// The recording's channels as a view sink takes them; throws McapError naming the file and the channel
// for one the view cannot serve (not JSON messages of a JSON Schema).
ReplayChannels replay_channels(const std::string& path, const McapFileInfo& info);

struct ReplayPacing {
  double rate = 1;  // recorded time per wall-clock time; 0 = no pacing
  // Polled while waiting and before each message: true ends the replay early.
  std::function<bool()> stop = [] { return false; };
  // Called before each publish() with the message's size; may block (a sink's clients catching up).
  std::function<void(size_t payload_bytes)> before_publish = [](size_t) {};
};

// A file up to this size is replayed in log-time order (held in memory); a larger one as written.
inline constexpr std::uintmax_t kSortedReplayBytes = 512ull << 20;

// Reads the file again from its start and publishes every message to the sink (already advertised with
// the channels) in log-time order, the first at once and each later one when its log time is due. Returns the messages
// published. Throws McapError as read_mcap does.
uint64_t replay_mcap(const std::string& path, const ReplayChannels& channels, Sink& sink, const ReplayPacing& pacing);

}  // namespace haptel::view
