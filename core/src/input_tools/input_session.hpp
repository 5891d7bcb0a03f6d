// One input plug-in on its own, without robot or pipeline: what `haptel input show` and
// `haptel record leap` drive. The plug-in is found and its parameters validated exactly as
// `haptel run` does it (plug-in registry, schema check with file/line/key errors), and the session owns
// the host clock handed to it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "haptel/input_abi.h"

namespace haptel::input_tools {

class InputSession {
 public:
  // The config's input: block. Throws config::ConfigError (bad config) or std::runtime_error (plug-in
  // not found, create failed: the plug-in's message).
  static std::unique_ptr<InputSession> from_config(const std::string& config_path,
                                                   const std::vector<std::string>& overrides, std::ostream& log);
  // A plug-in by name with key/value parameters (validated against its schema, defaults filled in).
  static std::unique_ptr<InputSession> from_params(const std::string& plugin,
                                                   const std::vector<std::pair<std::string, std::string>>& params,
                                                   std::ostream& log);
  ~InputSession();  // stop() then destroy

  std::string plugin_name() const;
  std::string run_mode() const;  // the config's run.mode; "realtime" for from_params (a live device)
  void start();                  // throws std::runtime_error with the plug-in's message
  void stop();
  void set_now_ns(int64_t t_ns);  // what host->now_ns() returns from now on
  // Throws std::runtime_error naming the status and the plug-in's message on a non-OK status.
  haptel_hand_sample sample(int64_t t_ns);

  struct Impl;

 private:
  explicit InputSession(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

enum class Pacing { Fast, Realtime };

struct ShowOptions {
  int n = 20;                    // samples to print; 0 = until stop
  double rate_hz = 10.0;         // samples per second of runtime time
  std::optional<Pacing> pacing;  // default: the config's run.mode
  bool json = false;             // one JSON object per line
};

// Prints samples at t_k = k / rate_hz on the session's clock: simulated (Fast: no waiting, what a
// --fast trial sees from a recording) or the wall clock (Realtime: what a live device gives). Returns
// the number printed. `stop` (e.g. Ctrl-C) ends it early.
int show(InputSession& session, const ShowOptions& options, std::ostream& out, const std::atomic<bool>& stop);

struct RecordOptions {
  std::string out;  // JSON-lines file to write (one Leap frame per line)
  std::string host = "127.0.0.1";
  int port = 6437;
  double seconds = 0.0;  // 0 = until stop
  std::string hand = "right";
};

// Records Leap frames with the leap plug-in's record_to, printing the tracking state about once a
// second to `status`. Returns the number of frames written. Ends after `seconds`, or when `stop` is set.
long record_leap(const RecordOptions& options, std::ostream& status, std::ostream& log, const std::atomic<bool>& stop);

}  // namespace haptel::input_tools
