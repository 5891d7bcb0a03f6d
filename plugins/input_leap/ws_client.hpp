// A WebSocket client that keeps itself connected: it runs its own I/O thread, connects, and after a
// failure or a drop reconnects with exponential backoff until stopped. Callbacks run on that thread.
//
// Implemented with websocketpp + standalone asio (Debian libwebsocketpp-dev, libasio-dev). websocketpp
// 0.8.2 does not compile as C++20 (template-id constructors), so ws_client.cpp is built as C++17 and
// this header deliberately includes nothing but the standard library: the C++20 plug-in code never
// sees websocketpp.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace haptel::leap {

struct WsClientOptions {
  std::string host = "127.0.0.1";
  int port = 6437;
  std::string path = "/v6.json";
  double backoff_min_s = 0.1;  // first retry delay; doubles per failure up to backoff_max_s
  double backoff_max_s = 2.0;
  double handshake_timeout_s = 2.0;
};

struct WsClientEvents {
  std::function<void()> on_open;                                              // connected; send requests now
  std::function<void(const std::string& text)> on_text;                       // one text message
  std::function<void(const std::string& reason, double retry_in_s)> on_down;  // failed or dropped
};

class WsClient {
 public:
  WsClient(WsClientOptions options, WsClientEvents events);
  ~WsClient();  // stop()
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;

  void start();  // spawns the I/O thread; returns at once (connecting happens there)
  void stop();   // closes, joins the thread; idempotent; returns within about a quarter second
  // Sends a text message on the open connection. Call it only from a callback (the I/O thread).
  bool send_text(const std::string& text);
  std::string url() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace haptel::leap
