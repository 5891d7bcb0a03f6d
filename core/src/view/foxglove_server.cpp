// Built as C++17 (see foxglove_server.hpp): websocketpp 0.8.2 headers are not valid C++20.
#include "view/foxglove_server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "view/page_assets.hpp"

namespace haptel::view {
namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;
using json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr uint8_t kOpMessageData = 0x01;
constexpr uint8_t kOpTime = 0x02;
constexpr int kStatusError = 2;
// A client message larger than this is refused by the transport (clients only send small JSON requests).
constexpr size_t kMaxClientMessageBytes = 64 * 1024;
// How often a client with frames waiting is offered them again while its socket is full.
constexpr std::chrono::milliseconds kRetryPeriod{10};
// How long close() lets the close handshakes run before the I/O thread is stopped regardless.
constexpr std::chrono::milliseconds kCloseGrace{250};

void put_le(std::string& out, uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xffu));
}

// The Message Data frame: opcode, subscription id (uint32 LE), log time (uint64 LE, ns), payload.
std::string message_frame(uint32_t subscription_id, uint64_t log_time_ns, std::string_view payload) {
  std::string frame;
  frame.reserve(13 + payload.size());
  frame.push_back(static_cast<char>(kOpMessageData));
  put_le(frame, subscription_id, 4);
  put_le(frame, log_time_ns, 8);
  frame.append(payload.data(), payload.size());
  return frame;
}

// The Time frame (capability "time"): opcode, the server's clock (uint64 LE, ns), here the trial's time.
std::string time_frame(uint64_t t_ns) {
  std::string frame;
  frame.push_back(static_cast<char>(kOpTime));
  put_le(frame, t_ns, 8);
  return frame;
}

std::string advertise_text(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema_json},
                    {"schemaEncoding", "jsonschema"}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string status_text(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

struct ClientState {
  std::map<uint32_t, uint32_t> channel_of;  // subscription id -> channel id
  std::deque<std::string> frames;           // waiting for the socket layer
  size_t frame_bytes = 0;
};
}  // namespace

struct FoxgloveServer::Impl {
  ServerOptions opt;
  // Declared first so it is destroyed last: the server and its connections refer to it.
  asio::io_context io;
  Server server;
  asio::steady_timer retry_timer{io};
  asio::steady_timer close_timer{io};
  std::thread thread;
  std::string session_id;
  uint16_t bound_port = 0;

  mutable std::mutex mutex;  // guards everything below: publish() runs on the caller's thread
  std::vector<Channel> channels;
  std::map<Hdl, ClientState, std::owner_less<Hdl>> clients;
  std::map<uint32_t, std::pair<uint64_t, std::string>> latest;  // channel -> log time, payload (latch_latest)
  mutable std::condition_variable changed;  // a subscription, a queue drained, a client gone, closed
  bool closed = false;
  // The trial's time as last sent (Time frames): a player follows the trial's clock, not the wall's,
  // in a --fast run or a replay. Only forward: a camera frame stamped earlier does not set it back.
  std::optional<uint64_t> clock_ns;
  std::atomic<bool> flush_posted{false};
  bool retry_armed = false;  // I/O thread only
  std::atomic<uint64_t> dropped{0};
  std::atomic<uint64_t> queued{0};

  explicit Impl(ServerOptions o) : opt(std::move(o)) {
    session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
    // The runtime prints its own address line; websocketpp's loggers would write to stdout per connection.
    server.clear_access_channels(websocketpp::log::alevel::all);
    server.clear_error_channels(websocketpp::log::elevel::all);
    server.init_asio(&io);
    server.set_reuse_addr(true);
    server.set_max_message_size(kMaxClientMessageBytes);
    server.set_max_http_body_size(kMaxClientMessageBytes);
    server.set_validate_handler([this](Hdl h) { return validate(h); });
    server.set_open_handler([this](Hdl h) { on_open(h); });
    server.set_close_handler([this](Hdl h) { forget(h); });
    server.set_fail_handler([this](Hdl h) { forget(h); });
    server.set_http_handler([this](Hdl h) { on_http(h); });
    server.set_message_handler([this](Hdl h, Server::message_ptr m) { on_message(h, m); });
  }

  void listen() {
    asio::error_code ec;
    const asio::ip::address address = asio::ip::make_address(opt.host, ec);
    if (ec) throw std::runtime_error("view: '" + opt.host + "' is not an IP address");
    server.listen(asio::ip::tcp::endpoint(address, opt.port), ec);
    if (!ec) server.start_accept(ec);
    if (ec)
      throw std::runtime_error("view: cannot listen on " + opt.host + ":" + std::to_string(opt.port) + ": " +
                               ec.message());
    bound_port = server.get_local_endpoint(ec).port();
    thread = std::thread([this] { io.run(); });
  }

  // Only clients that offer the protocol's subprotocol are accepted (the spec: the server must select it).
  bool validate(Hdl h) {
    Server::connection_ptr con = server.get_con_from_hdl(h);
    const std::vector<std::string>& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      con->set_body(std::string("the live view speaks only the ") + kSubprotocol + " subprotocol\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol);
    return true;
  }

  void send_text(Hdl h, const std::string& text) {
    websocketpp::lib::error_code ec;
    server.send(h, text, websocketpp::frame::opcode::text, ec);  // a closing connection: nothing to do
  }

  void on_open(Hdl h) {
    if (opt.client_kernel_send_bytes > 0) {
      asio::error_code ec;  // a refused size leaves the system's: only the losses start later
      server.get_con_from_hdl(h)->get_raw_socket().set_option(
          asio::socket_base::send_buffer_size(opt.client_kernel_send_bytes), ec);
    }
    const json info{{"op", "serverInfo"},
                    {"name", opt.name},
                    {"capabilities", json::array({"time"})},
                    {"supportedEncodings", json::array({"json"})},
                    {"metadata", json::object()},
                    {"sessionId", session_id}};
    std::string advert;
    {
      std::lock_guard<std::mutex> lock(mutex);
      clients[h];
      if (!channels.empty()) advert = advertise_text(channels);
    }
    send_text(h, info.dump());
    if (!advert.empty()) send_text(h, advert);
  }

  void forget(Hdl h) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = clients.find(h);
    if (it == clients.end()) return;
    queued -= it->second.frames.size();  // never delivered: neither queued any more nor dropped by choice
    dropped += it->second.frames.size();
    clients.erase(it);
    changed.notify_all();
    if (closed && clients.empty()) io.stop();  // every close handshake done: no need to wait out the grace
  }

  void on_http(Hdl h) {
    Server::connection_ptr con = server.get_con_from_hdl(h);
    std::string resource = con->get_resource();
    resource = resource.substr(0, resource.find_first_of("?#"));
    if (resource == "/") resource = "/index.html";
    for (size_t i = 0; i < kPageAssetCount; ++i) {
      const PageAsset& a = kPageAssets[i];
      if (resource != a.path) continue;
      con->set_status(websocketpp::http::status_code::ok);
      con->append_header("Content-Type", a.content_type);
      con->append_header("Cache-Control", "no-store");
      con->set_body(std::string(reinterpret_cast<const char*>(a.data), a.size));
      return;
    }
    con->set_status(websocketpp::http::status_code::not_found);
    con->append_header("Content-Type", "text/plain; charset=utf-8");
    con->set_body("not found: " + resource + "\n");
  }

  void on_message(Hdl h, const Server::message_ptr& m) {
    if (m->get_opcode() != websocketpp::frame::opcode::text) {
      send_text(h, status_text(kStatusError, "binary client messages are not supported (no clientPublish)"));
      return;
    }
    std::string error;
    try {
      error = handle_request(h, json::parse(m->get_payload()));
    } catch (const json::exception& e) {
      error = std::string("malformed message: ") + e.what();
    }
    if (!error.empty()) send_text(h, status_text(kStatusError, error));
  }

  // One client request; returns what was wrong with it ("" = nothing).
  std::string handle_request(Hdl h, const json& request) {
    if (!request.is_object() || !request.contains("op") || !request["op"].is_string())
      return "a client message must be a JSON object with a string \"op\"";
    const std::string op = request["op"].get<std::string>();
    if (op == "subscribe") return subscribe(h, request);
    if (op == "unsubscribe") return unsubscribe(h, request);
    return "unsupported op \"" + op + "\"";
  }

  std::string subscribe(Hdl h, const json& request) {
    if (!request.contains("subscriptions") || !request["subscriptions"].is_array())
      return "subscribe: \"subscriptions\" must be an array";
    std::lock_guard<std::mutex> lock(mutex);
    auto client = clients.find(h);
    if (client == clients.end()) return "";
    std::string errors;
    for (const json& s : request["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
          !s["channelId"].is_number_unsigned()) {
        errors += "subscribe: each subscription needs unsigned \"id\" and \"channelId\"; ";
        continue;
      }
      const uint64_t id = s["id"].get<uint64_t>();
      const uint64_t channel = s["channelId"].get<uint64_t>();
      const bool known =
          std::any_of(channels.begin(), channels.end(), [&](const Channel& c) { return c.id == channel; });
      if (id > UINT32_MAX) {
        errors += "subscribe: subscription id " + std::to_string(id) + " does not fit 32 bits; ";
      } else if (!known) {
        errors += "subscribe: no channel " + std::to_string(channel) + "; ";
      } else if (client->second.channel_of.count(static_cast<uint32_t>(id))) {
        errors += "subscribe: subscription id " + std::to_string(id) + " is already in use; ";
      } else {
        client->second.channel_of[static_cast<uint32_t>(id)] = static_cast<uint32_t>(channel);
        send_latest(client->second, static_cast<uint32_t>(id), static_cast<uint32_t>(channel));
      }
    }
    changed.notify_all();
    return errors.empty() ? "" : errors.substr(0, errors.size() - 2);
  }

  // Under the mutex, on the I/O thread: a new subscription's first frame is its channel's latest message.
  void send_latest(ClientState& client, uint32_t subscription, uint32_t channel) {
    const auto it = latest.find(channel);
    if (it == latest.end()) return;
    client.frames.push_back(message_frame(subscription, it->second.first, it->second.second));
    client.frame_bytes += client.frames.back().size();
    ++queued;
    if (!flush_posted.exchange(true)) asio::post(io, [this] { flush(); });
  }

  bool has_room(size_t payload_bytes) const {
    for (const auto& entry : clients) {
      const ClientState& c = entry.second;
      const size_t n = c.channel_of.size() + 1;  // and a Time frame
      if (!c.frames.empty() && (c.frames.size() + n > opt.client_queue_messages ||
                                c.frame_bytes + n * (payload_bytes + 13) > opt.client_queue_bytes))
        return false;
    }
    return true;
  }

  std::string unsubscribe(Hdl h, const json& request) {
    if (!request.contains("subscriptionIds") || !request["subscriptionIds"].is_array())
      return "unsubscribe: \"subscriptionIds\" must be an array";
    std::lock_guard<std::mutex> lock(mutex);
    auto client = clients.find(h);
    if (client == clients.end()) return "";
    std::string errors;
    for (const json& id : request["subscriptionIds"]) {
      if (!id.is_number_unsigned() || id.get<uint64_t>() > UINT32_MAX ||
          !client->second.channel_of.erase(static_cast<uint32_t>(id.get<uint64_t>())))
        errors += "unsubscribe: no subscription " + id.dump() + "; ";
    }
    return errors.empty() ? "" : errors.substr(0, errors.size() - 2);
  }

  // One frame for a client, or none (counted as dropped) when its queue is full.
  bool enqueue(ClientState& client, std::string frame) {
    if (client.frames.size() >= opt.client_queue_messages ||
        client.frame_bytes + frame.size() > opt.client_queue_bytes) {
      ++dropped;
      return false;
    }
    client.frame_bytes += frame.size();
    client.frames.push_back(std::move(frame));
    ++queued;
    return true;
  }

  // Caller's thread: queue the frame for every subscription to the channel, or drop it for a full client;
  // before it, a Time frame when the trial's clock moved on.
  void publish(uint32_t channel_id, uint64_t log_time_ns, std::string_view payload) {
    bool any = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closed) return;
      if (opt.latch_latest) latest[channel_id] = {log_time_ns, std::string(payload)};
      if (!clock_ns || log_time_ns > *clock_ns) {
        clock_ns = log_time_ns;
        for (auto& [hdl, client] : clients) any = enqueue(client, time_frame(log_time_ns)) || any;
      }
      for (auto& [hdl, client] : clients)
        for (const auto& [subscription, channel] : client.channel_of)
          if (channel == channel_id) any = enqueue(client, message_frame(subscription, log_time_ns, payload)) || any;
    }
    if (any && !flush_posted.exchange(true)) asio::post(io, [this] { flush(); });
  }

  // I/O thread: hand each client's waiting frames to its socket layer while that is below its bound.
  void flush() {
    flush_posted = false;
    std::vector<Hdl> hdls;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& entry : clients) hdls.push_back(entry.first);
    }
    bool waiting = false;
    for (const Hdl& h : hdls) {
      websocketpp::lib::error_code ec;
      Server::connection_ptr con = server.get_con_from_hdl(h, ec);
      if (ec || !con) continue;
      while (true) {
        std::string frame;
        {
          std::lock_guard<std::mutex> lock(mutex);
          auto it = clients.find(h);
          if (it == clients.end() || it->second.frames.empty()) break;
          if (con->get_buffered_amount() >= opt.client_socket_bytes) {
            waiting = true;
            break;
          }
          frame = std::move(it->second.frames.front());
          it->second.frames.pop_front();
          it->second.frame_bytes -= frame.size();
          --queued;
        }
        con->send(frame, websocketpp::frame::opcode::binary);
      }
    }
    changed.notify_all();
    if (waiting && !retry_armed) {
      retry_armed = true;
      retry_timer.expires_after(kRetryPeriod);
      retry_timer.async_wait([this](const asio::error_code& e) {
        retry_armed = false;
        if (!e) flush();
      });
    }
  }

  void advertise(const std::vector<Channel>& list) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      channels = list;
    }
    asio::post(io, [this] {
      std::vector<Hdl> hdls;
      std::string text;
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (auto& entry : clients) hdls.push_back(entry.first);
        text = advertise_text(channels);
      }
      for (const Hdl& h : hdls) send_text(h, text);
    });
  }

  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (closed) return;
      closed = true;
    }
    changed.notify_all();
    asio::post(io, [this] {
      websocketpp::lib::error_code ec;
      server.stop_listening(ec);
      retry_timer.cancel();
      std::vector<Hdl> hdls;
      {
        std::lock_guard<std::mutex> lock(mutex);
        for (auto& entry : clients) hdls.push_back(entry.first);
      }
      for (const Hdl& h : hdls) server.close(h, websocketpp::close::status::going_away, "trial over", ec);
      if (hdls.empty()) io.stop();
      // A stalled client never completes its close handshake: stop the thread after a grace period.
      close_timer.expires_after(kCloseGrace);
      close_timer.async_wait([this](const asio::error_code&) { io.stop(); });
    });
    if (thread.joinable()) thread.join();
    // What is still queued (a stalled client's backlog) will never be delivered.
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& entry : clients) {
      dropped += entry.second.frames.size();
      queued -= entry.second.frames.size();
      entry.second.frames.clear();
      entry.second.frame_bytes = 0;
    }
  }
};

ServerOptions parse_view_address(std::string_view text) {
  ServerOptions options;
  if (text.empty()) return options;
  const size_t colon = text.rfind(':');
  if (colon == std::string_view::npos)
    throw std::invalid_argument("--view '" + std::string(text) + "': expected ADDR:PORT, e.g. 127.0.0.1:8765");
  std::string host(text.substr(0, colon));
  const std::string port(text.substr(colon + 1));
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") host = "127.0.0.1";
  asio::error_code ec;
  asio::ip::make_address(host, ec);
  if (ec || host.empty())
    throw std::invalid_argument("--view '" + std::string(text) + "': '" + host + "' is not an IP address");
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoul(port) > 65535)
    throw std::invalid_argument("--view '" + std::string(text) + "': the port must be 0-65535 (0 = any free port)");
  options.host = host;
  options.port = static_cast<uint16_t>(std::stoul(port));
  return options;
}

FoxgloveServer::FoxgloveServer(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->listen();
}

FoxgloveServer::~FoxgloveServer() { close(); }

void FoxgloveServer::advertise(const std::vector<Channel>& channels) { impl_->advertise(channels); }

void FoxgloveServer::publish(uint32_t channel_id, uint64_t log_time_ns, std::string_view json) {
  impl_->publish(channel_id, log_time_ns, json);
}

void FoxgloveServer::close() { impl_->close(); }

uint64_t FoxgloveServer::dropped() const { return impl_->dropped; }

std::string FoxgloveServer::host() const { return impl_->opt.host; }

uint16_t FoxgloveServer::port() const { return impl_->bound_port; }

std::string FoxgloveServer::ws_url() const {
  const std::string& h = impl_->opt.host;
  const bool v6 = h.find(':') != std::string::npos;
  return "ws://" + (v6 ? "[" + h + "]" : h) + ":" + std::to_string(port()) + "/";
}

std::string FoxgloveServer::page_url() const { return "http" + ws_url().substr(2); }

size_t FoxgloveServer::client_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->clients.size();
}

size_t FoxgloveServer::subscription_count() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  size_t n = 0;
  for (const auto& entry : impl_->clients) n += entry.second.channel_of.size();
  return n;
}

uint64_t FoxgloveServer::queued() const { return impl_->queued; }

bool FoxgloveServer::wait_for_subscriber(std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout, [this] {
    return std::any_of(impl_->clients.begin(), impl_->clients.end(),
                       [](const auto& entry) { return !entry.second.channel_of.empty(); });
  });
}

bool FoxgloveServer::wait_for_room(size_t payload_bytes, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(impl_->mutex);
  return impl_->changed.wait_for(lock, timeout,
                                 [this, payload_bytes] { return impl_->closed || impl_->has_room(payload_bytes); });
}

}  // namespace haptel::view
