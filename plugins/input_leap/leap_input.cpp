// INPUT plug-in "leap": the operator's hand from a Leap Motion, through the Leap service's WebSocket
// JSON protocol v6 (ws://127.0.0.1:6437/v6.json) or, when asked and found, Ultraleap's LeapC library.
// See README.md for frames, parameters and the clutch.
//
// Threads: the transport (WebSocket client or LeapC poller) runs on its own I/O thread, which parses
// frames, converts them with leap_hand_to_L (the one conversion) and publishes the newest reading into
// a lock-free triple buffer. sample() only reads that buffer and the clock, so the control loop never
// waits for the device.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <haptel/sdk/plugin.hpp>
#include <haptel/sdk/types.hpp>
#include <memory>
#include <string>

#include "hand_reading.hpp"
#include "latest_value.hpp"
#include "leap_frame.hpp"
#include "leapc_client.hpp"
#include "ws_client.hpp"

namespace {

using haptel::sdk::ConfigError;
namespace leap = haptel::leap;

constexpr haptel_param_spec kParams[] = {
    {"host", HAPTEL_PARAM_STRING, "", "127.0.0.1", "Leap service host"},
    {"port", HAPTEL_PARAM_INT, "", "6437", "Leap service WebSocket port"},
    {"path", HAPTEL_PARAM_STRING, "", "/v6.json", "WebSocket path; selects the JSON protocol version"},
    {"hand", HAPTEL_PARAM_STRING, "", "right", "which hand drives the robot: right, left or first"},
    {"min_confidence", HAPTEL_PARAM_NUMBER, "", "0.2", "hands below this confidence (0..1) are not tracked"},
    {"stale_timeout_s", HAPTEL_PARAM_NUMBER, "s", "0.25", "no frame for this long -> tracking_valid = 0"},
    {"reconnect_min_s", HAPTEL_PARAM_NUMBER, "s", "0.1", "first reconnect delay (doubles per failure)"},
    {"reconnect_max_s", HAPTEL_PARAM_NUMBER, "s", "2.0", "longest reconnect delay"},
    {"clutch_source", HAPTEL_PARAM_STRING, "", "key",
     "key: the runtime's space key (this plug-in reports clutch = 0); pinch: pinch strength"},
    {"pinch_threshold", HAPTEL_PARAM_NUMBER, "", "0.8", "clutch engaged while pinchStrength > this (0..1)"},
    {"record_to", HAPTEL_PARAM_STRING, "", "", "if set, write every received frame to this JSON-lines file"},
    {"transport", HAPTEL_PARAM_STRING, "", "websocket",
     "websocket; leapc (Ultraleap's libLeapC.so, required); auto (LeapC if found, else the WebSocket)"},
    {"leapc_search_path", HAPTEL_PARAM_STRING, "",
     "/usr/lib/ultraleap-hand-tracking-service:/opt/ultraleap/LeapSDK/lib:/usr/local/lib",
     "':'-separated folders holding libLeapC.so ($LEAPSDK_INSTALL_LOCATION/lib is tried first)"},
};

// What the I/O thread hands to sample(): plain data only (copied through the triple buffer).
struct Latest {
  int32_t connected = 0;
  int32_t tracking = 0;
  int32_t clutch = 0;
  double T_L_H[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double g_h = 0.0;
  int64_t received_ns = 0;  // steady clock when the frame (or the connection event) arrived
};

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double unit_interval(const haptel::sdk::Params& p, const char* key) {
  const double v = p.number(key);
  if (!(v >= 0.0 && v <= 1.0))
    throw ConfigError(std::string(key) + ": expected a number in [0, 1], got " + p.string(key));
  return v;
}

double positive(const haptel::sdk::Params& p, const char* key) {
  const double v = p.number(key);
  if (!(v > 0.0)) throw ConfigError(std::string(key) + ": expected a number > 0, got " + p.string(key));
  return v;
}

class LeapInput final : public haptel::sdk::InputDevice {
 public:
  LeapInput(const haptel::sdk::Host& host, const haptel::sdk::Params& p) : host_(host) {
    leap::WsClientOptions ws;
    ws.host = p.string("host");
    const int64_t port = p.integer("port");
    if (port < 1 || port > 65535) throw ConfigError("port: expected 1..65535, got " + p.string("port"));
    ws.port = static_cast<int>(port);
    ws.path = p.string("path");
    if (ws.path.empty() || ws.path[0] != '/')
      throw ConfigError("path: expected a URL path starting with '/', got '" + ws.path + "'");
    ws.backoff_min_s = positive(p, "reconnect_min_s");
    ws.backoff_max_s = positive(p, "reconnect_max_s");
    if (ws.backoff_max_s < ws.backoff_min_s) throw ConfigError("reconnect_max_s: must be >= reconnect_min_s");
    try {
      rules_.hand = leap::parse_hand_choice(p.string("hand"));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("hand: ") + e.what());
    }
    try {
      rules_.clutch = leap::parse_clutch_source(p.string("clutch_source"));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("clutch_source: ") + e.what());
    }
    rules_.min_confidence = unit_interval(p, "min_confidence");
    rules_.pinch_threshold = unit_interval(p, "pinch_threshold");
    stale_timeout_ns_ = static_cast<int64_t>(positive(p, "stale_timeout_s") * 1e9);

    const std::string record_to = p.string("record_to");
    if (!record_to.empty()) {
      recording_ = std::make_unique<std::ofstream>(record_to, std::ios::out | std::ios::trunc);
      if (!*recording_)
        throw ConfigError("record_to: cannot open '" + record_to + "' for writing: " + std::strerror(errno));
    }

    const std::string transport = p.string("transport");
    if (transport != "websocket" && transport != "leapc" && transport != "auto")
      throw ConfigError("transport: expected websocket, leapc or auto, got '" + transport + "'");
    if (transport != "websocket") {
      leap::LeapCOptions lc;
      lc.search_dirs = leap::leapc_search_dirs(p.string("leapc_search_path"));
      lc.backoff_min_s = ws.backoff_min_s;
      lc.backoff_max_s = ws.backoff_max_s;
      leap::LeapCEvents ev;
      ev.on_open = [this] { on_open(); };
      ev.on_frame = [this](const leap::LeapFrame& f) { on_frame(f, nullptr); };
      ev.on_down = [this](const std::string& reason, double retry_s) { on_down(reason, retry_s); };
      std::string report;
      leapc_ = leap::LeapCClient::open(lc, std::move(ev), report);
      if (!leapc_ && transport == "leapc") throw ConfigError("transport leapc: " + report);
      if (leapc_) {
        source_ = "LeapC (" + leapc_->library_path() + ")";
      } else {
        host_.info(report + "; using the WebSocket protocol instead");  // its absence is not an error
      }
    }
    if (!leapc_) {
      leap::WsClientEvents ev;
      ev.on_open = [this] { on_open(); };
      ev.on_text = [this](const std::string& text) { on_text(text); };
      ev.on_down = [this](const std::string& reason, double retry_s) { on_down(reason, retry_s); };
      client_ = std::make_unique<leap::WsClient>(ws, std::move(ev));
      source_ = client_->url();
    }
  }

  ~LeapInput() override { stop(); }

  static std::span<const haptel_param_spec> params() { return kParams; }

  haptel_status start() override {
    if (running_) return HAPTEL_OK;
    host_.info("connecting to " + source_);
    if (client_) client_->start();
    if (leapc_) leapc_->start();
    running_ = true;
    return HAPTEL_OK;
  }

  void stop() noexcept override {
    if (!running_) return;
    running_ = false;
    if (client_) client_->stop();
    if (leapc_) leapc_->stop();
    if (recording_) recording_->flush();
    try {
      host_.info("stopped: connections=" + std::to_string(connections_) + " frames=" + std::to_string(frames_) +
                 " rejected=" + std::to_string(rejected_) + " tracked=" + std::to_string(tracked_));
    } catch (...) {
    }
  }

  // Control loop: never waits. Reads the newest reading and judges its age against the steady clock.
  haptel_status sample(int64_t t_ns, haptel_hand_sample& out) override {
    if (!running_) return fail(HAPTEL_E_STATE, "sample() called before start()");
    Latest latest;
    if (!latest_.read(latest)) {
      fill(out, Latest{}, t_ns, false);
      return HAPTEL_OK;
    }
    const int64_t age_ns = steady_now_ns() - latest.received_ns;
    const bool fresh = age_ns <= stale_timeout_ns_;
    fill(out, latest, t_ns - age_ns, latest.connected != 0 && latest.tracking != 0 && fresh);
    return HAPTEL_OK;
  }

 private:
  static void fill(haptel_hand_sample& out, const Latest& l, int64_t t_ns, bool tracking) {
    out.t_ns = t_ns;
    std::memcpy(out.T_L_H, l.T_L_H, sizeof(out.T_L_H));
    out.g_h = l.g_h;
    out.tracking_valid = tracking ? 1 : 0;
    out.clutch = tracking && l.clutch != 0 ? 1 : 0;
  }

  // ---- I/O thread ------------------------------------------------------------------------------------
  void on_open() {
    ++connections_;
    host_.info("connected to " + source_);
    if (client_) {
      // Frames even when another application has the focus (protocols.md §3.1; LeapC: policy flag).
      client_->send_text(R"({"background":true})");
      client_->send_text(R"({"focused":true})");
    }
    held_.connected = 1;
    held_.tracking = 0;
    held_.received_ns = steady_now_ns();
    latest_.publish(held_);
  }

  void on_down(const std::string& reason, double retry_s) {
    held_.connected = 0;
    held_.tracking = 0;
    held_.received_ns = steady_now_ns();
    latest_.publish(held_);
    ++failures_;
    // Say it once per outage, not on every retry while the service is away.
    if (!reported_down_) {
      char retry[32];
      std::snprintf(retry, sizeof retry, "%.3g", retry_s);
      host_.warn(source_ + ": " + reason + "; tracking lost; retrying in " + retry +
                 " s (backoff up to reconnect_max_s). Is the Leap service running?");
      reported_down_ = true;
    }
  }

  void on_text(const std::string& text) {
    leap::ParsedMessage msg;
    try {
      msg = leap::parse_message(text);
    } catch (const std::exception& e) {
      ++rejected_;
      if (rejected_ <= 5 || rejected_ % 1000 == 0)
        host_.warn("rejected message #" + std::to_string(rejected_) + ": " + e.what());
      return;
    }
    if (msg.kind == leap::MessageKind::Version) {
      reported_down_ = false;
      host_.info("service " + (msg.service_version.empty() ? std::string("(no serviceVersion)") : msg.service_version) +
                 " speaks protocol v" + std::to_string(msg.version));
      if (msg.version != 6) host_.warn("expected protocol v6; frames are parsed as v6 anyway");
      return;
    }
    if (msg.kind != leap::MessageKind::Frame) return;
    on_frame(msg.frame, &text);
  }

  // A frame from either transport; `raw` is the wire text when there is one (recorded verbatim).
  void on_frame(const leap::LeapFrame& frame, const std::string* raw) {
    ++frames_;
    reported_down_ = false;
    const leap::HandReading r = leap::read_hand(frame, rules_);
    held_.connected = 1;
    held_.tracking = r.tracking ? 1 : 0;
    if (r.tracking) {
      ++tracked_;
      haptel::sdk::from_isometry(r.pose.T_L_H, held_.T_L_H);
      held_.g_h = r.pose.g_h;
      held_.clutch = r.clutch ? 1 : 0;
    } else {
      held_.clutch = 0;  // the last tracked pose stays, so a consumer that ignores the flag sees no jump
    }
    held_.received_ns = steady_now_ns();
    latest_.publish(held_);
    if (recording_) write_line(raw != nullptr ? *raw : leap::to_v6_json(frame));
  }

  // One frame per line: JSON never has a raw newline inside a string, so dropping them is lossless.
  void write_line(const std::string& text) {
    for (char c : text) *recording_ << (c == '\n' || c == '\r' ? ' ' : c);
    *recording_ << '\n';
    recording_->flush();
  }

  haptel::sdk::Host host_;
  leap::ReadingRules rules_;
  int64_t stale_timeout_ns_ = 0;
  std::unique_ptr<std::ofstream> recording_;
  std::unique_ptr<leap::WsClient> client_;  // one of the two transports
  std::unique_ptr<leap::LeapCClient> leapc_;
  std::string source_;  // where frames come from, for messages
  leap::LatestValue<Latest> latest_;
  bool running_ = false;
  // Owned by the I/O thread while running; read by stop() after the thread has joined.
  Latest held_;
  bool reported_down_ = false;
  uint64_t connections_ = 0, frames_ = 0, rejected_ = 0, tracked_ = 0, failures_ = 0;
};

}  // namespace

HAPTEL_EXPORT_INPUT(LeapInput, "leap", "1.0.0")
