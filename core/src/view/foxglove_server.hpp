// The live view of a running trial: a WebSocket server speaking the Foxglove WebSocket protocol
// (subprotocol foxglove.websocket.v1, JSON messages described by JSON schemas), so Foxglove or Lichtblick
// connect to a trial as to a robot, and serving the built-in page (page/) on plain HTTP GET from the same
// port.
//
// The server declares the protocol's "time" capability: with the first message of each later log time it
// sends a Time frame, so a player follows the trial's clock (a --fast run, a replay) rather than the wall's.
//
// The server runs on its own I/O thread. publish() only copies the message into a bounded queue per
// subscribed client and returns: a slow or stalled client loses messages (counted by dropped()) and never
// holds up the caller.
//
// This header exposes only the standard library: the implementation is a C++17 translation unit because
// websocketpp 0.8.2 (Debian 12) is not valid C++20.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "view/sink.hpp"

namespace haptel::view {

struct ServerOptions {
  std::string host = "127.0.0.1";  // loopback unless another address is asked for
  uint16_t port = 8765;            // 0 = an ephemeral port (port() tells which)
  std::string name = "haptel";     // serverInfo.name
  // A client's backlog: frames waiting in our queue beyond what the socket layer holds.
  size_t client_queue_messages = 256;
  size_t client_queue_bytes = 8u << 20;
  // Bytes handed to the socket layer of one client and not yet written: past this, frames wait in the queue.
  size_t client_socket_bytes = 1u << 20;
  // The kernel's send buffer of each client's socket (SO_SNDBUF; 0 = the system's, autotuned up to
  // megabytes, seconds of a trial's view that a stalled client would see late rather than lose).
  int client_kernel_send_bytes = 256 * 1024;
  // Keep each channel's latest message and send it to a new subscription first: a client that joins a
  // replay late, or after it ended, sees its current state at once.
  bool latch_latest = false;
};

// "ADDR:PORT", "[V6ADDR]:PORT" or "" (the defaults) -> options; throws std::invalid_argument saying why.
ServerOptions parse_view_address(std::string_view text);

class FoxgloveServer final : public Sink {
 public:
  // Binds and starts listening; throws std::runtime_error naming the address when it cannot.
  explicit FoxgloveServer(ServerOptions options);
  ~FoxgloveServer() override;
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  void advertise(const std::vector<Channel>& channels) override;
  void publish(uint32_t channel_id, uint64_t log_time_ns, std::string_view json) override;
  void close() override;  // closes every connection and stops the I/O thread; idempotent
  uint64_t dropped() const override;

  std::string host() const;
  uint16_t port() const;  // the port actually bound
  std::string ws_url() const;
  std::string page_url() const;
  // Open WebSocket connections and their subscriptions in total (tests wait on these).
  size_t client_count() const;
  size_t subscription_count() const;
  // Messages queued for clients (accepted by publish, not dropped).
  uint64_t queued() const;
  // Blocks until some client has subscribed to a channel, or the timeout passes; true when one has.
  bool wait_for_subscriber(std::chrono::milliseconds timeout) const;
  // Blocks until every client can queue a message of payload_bytes on each of its subscriptions without
  // dropping it, or the timeout passes; true when they can. A replay that goes as fast as its clients take
  // it waits on this before each publish().
  bool wait_for_room(size_t payload_bytes, std::chrono::milliseconds timeout) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::view
