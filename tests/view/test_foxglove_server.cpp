// The live view server against real sockets: the Foxglove WebSocket protocol as a client sees it on the
// wire (handshake, serverInfo, advertise, subscribe, Message Data frames byte for byte, unsubscribe,
// status for bad requests), a stalled client that never reads, and the built-in page over HTTP.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "raw_ws_client.hpp"
#include "view/foxglove_server.hpp"

namespace haptel::view {
namespace {
using nlohmann::json;
using test::RawWsClient;

// Waits for something the server's I/O thread does (a subscription taking effect); fails after 10 s.
bool eventually(const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::vector<Channel> two_channels() {
  return {{1, "/tf", "foxglove.FrameTransforms", R"({"type":"object","title":"tf"})"},
          {2, "/armbands", "haptel.Armbands", R"({"type":"object","properties":{"forearm":{"type":"array"}}})"}};
}

ServerOptions ephemeral() {
  ServerOptions o;
  o.port = 0;
  return o;
}

json read_json(RawWsClient& c) {
  auto text = c.read_text();
  if (!text) return json();
  return json::parse(*text);
}

// A connected client that has read serverInfo and advertise.
std::unique_ptr<RawWsClient> connect_client(FoxgloveServer& server) {
  auto c = std::make_unique<RawWsClient>(server.port());
  const std::string head = c->handshake();
  EXPECT_NE(head.find(" 101 "), std::string::npos) << head;
  EXPECT_EQ(read_json(*c)["op"], "serverInfo");
  EXPECT_EQ(read_json(*c)["op"], "advertise");
  return c;
}

void subscribe(FoxgloveServer& server, RawWsClient& c, uint32_t id, uint32_t channel) {
  const size_t before = server.subscription_count();
  c.send_text(json{{"op", "subscribe"}, {"subscriptions", {{{"id", id}, {"channelId", channel}}}}}.dump());
  ASSERT_TRUE(eventually([&] { return server.subscription_count() == before + 1; }));
}

uint64_t le(const std::string& bytes, size_t offset, int n) {
  uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<uint8_t>(bytes[offset + static_cast<size_t>(i)]);
  return v;
}

TEST(FoxgloveServer, BindsLoopbackOnAnEphemeralPortByDefaultWhenAskedForPortZero) {
  FoxgloveServer server(ephemeral());
  EXPECT_EQ(server.host(), "127.0.0.1");
  EXPECT_NE(server.port(), 0);
  EXPECT_EQ(server.ws_url(), "ws://127.0.0.1:" + std::to_string(server.port()) + "/");
  EXPECT_EQ(server.page_url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  EXPECT_EQ(ServerOptions().host, "127.0.0.1");
  EXPECT_EQ(ServerOptions().port, 8765);
}

TEST(FoxgloveServer, APortInUseIsAClearError) {
  FoxgloveServer first(ephemeral());
  ServerOptions same;
  same.port = first.port();
  try {
    FoxgloveServer second(same);
    FAIL() << "a second server bound the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())), std::string::npos) << e.what();
  }
}

TEST(FoxgloveServer, HandshakeSelectsTheSubprotocolAndSendsServerInfoThenAdvertise) {
  FoxgloveServer server(ephemeral());
  server.advertise(two_channels());
  RawWsClient c(server.port());
  const std::string head = c.handshake();
  EXPECT_NE(head.find("HTTP/1.1 101"), std::string::npos) << head;
  EXPECT_NE(head.find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos) << head;

  const json info = read_json(c);
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "haptel");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  EXPECT_EQ(info["supportedEncodings"], json::array({"json"}));
  EXPECT_TRUE(info["metadata"].is_object());
  EXPECT_TRUE(info["sessionId"].is_string());

  const json ad = read_json(c);
  ASSERT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 2u);
  const auto expected = two_channels();
  for (size_t i = 0; i < 2; ++i) {
    const json& ch = ad["channels"][i];
    EXPECT_EQ(ch["id"], expected[i].id);
    EXPECT_EQ(ch["topic"], expected[i].topic);
    EXPECT_EQ(ch["encoding"], "json");
    EXPECT_EQ(ch["schemaName"], expected[i].schema_name);
    EXPECT_EQ(ch["schema"], expected[i].schema_json);
    EXPECT_EQ(ch["schemaEncoding"], "jsonschema");
  }
}

TEST(FoxgloveServer, AdvertiseAfterAClientConnectedReachesIt) {
  FoxgloveServer server(ephemeral());
  RawWsClient c(server.port());
  c.handshake();
  EXPECT_EQ(read_json(c)["op"], "serverInfo");
  server.advertise(two_channels());
  const json ad = read_json(c);
  EXPECT_EQ(ad["op"], "advertise");
  EXPECT_EQ(ad["channels"].size(), 2u);
}

TEST(FoxgloveServer, AClientWithoutTheSubprotocolIsRefused) {
  FoxgloveServer server(ephemeral());
  RawWsClient c(server.port());
  const std::string head = c.handshake("Sec-WebSocket-Protocol: chat\r\n");
  EXPECT_EQ(head.find(" 101 "), std::string::npos) << head;
  EXPECT_NE(head.find(" 400 "), std::string::npos) << head;
  RawWsClient none(server.port());
  EXPECT_EQ(none.handshake("").find(" 101 "), std::string::npos);
}

TEST(FoxgloveServer, MessageDataFramesAreByteExactAndOnlyForSubscribedChannels) {
  FoxgloveServer server(ephemeral());
  server.advertise(two_channels());
  auto c = connect_client(server);
  subscribe(server, *c, 7, 2);

  const uint64_t t_ns = 0x0102030405060708ull;
  server.publish(1, 11, R"({"not":"subscribed"})");
  server.publish(2, t_ns, R"({"forearm":[1,2,3,4]})");
  auto frame = c->read_binary();
  ASSERT_TRUE(frame);
  const std::string expected_head("\x01\x07\x00\x00\x00\x08\x07\x06\x05\x04\x03\x02\x01", 13);
  EXPECT_EQ(frame->substr(0, 13), expected_head);
  EXPECT_EQ(frame->substr(13), R"({"forearm":[1,2,3,4]})");
  EXPECT_EQ(le(*frame, 1, 4), 7u);
  EXPECT_EQ(le(*frame, 5, 8), t_ns);
}

// The "time" capability: a Time frame (opcode 0x02, uint64 LE ns) before the first message of each later
// log time; an earlier stamp (a camera frame of a --fast run) does not set the clock back.
TEST(FoxgloveServer, TimeFramesCarryTheTrialsClockForwardOnly) {
  FoxgloveServer server(ephemeral());
  server.advertise(two_channels());
  auto c = connect_client(server);
  subscribe(server, *c, 7, 2);
  for (const uint64_t t_ns : std::vector<uint64_t>{5, 5, 3, 0x0102030405060709}) server.publish(2, t_ns, "{}");
  std::vector<std::string> frames;
  while (frames.size() < 6) {
    auto frame = c->read_binary(5000, true);
    ASSERT_TRUE(frame);
    frames.push_back(*frame);
  }
  EXPECT_EQ(frames[0], std::string("\x02\x05\x00\x00\x00\x00\x00\x00\x00", 9));
  EXPECT_EQ(frames[1][0], '\x01');
  EXPECT_EQ(le(frames[1], 5, 8), 5u);
  EXPECT_EQ(le(frames[2], 5, 8), 5u) << "no Time frame for the same time";
  EXPECT_EQ(frames[3][0], '\x01') << "no Time frame back to 3 ns";
  EXPECT_EQ(le(frames[3], 5, 8), 3u);
  EXPECT_EQ(frames[4], std::string("\x02\x09\x07\x06\x05\x04\x03\x02\x01", 9));
  EXPECT_EQ(le(frames[5], 5, 8), 0x0102030405060709u);
}

TEST(FoxgloveServer, UnsubscribeStopsThatSubscriptionOnly) {
  FoxgloveServer server(ephemeral());
  server.advertise(two_channels());
  auto c = connect_client(server);
  subscribe(server, *c, 3, 2);
  c->send_text(R"({"op":"unsubscribe","subscriptionIds":[3]})");
  ASSERT_TRUE(eventually([&] { return server.subscription_count() == 0; }));
  subscribe(server, *c, 4, 1);
  // Frames of one client keep publish order: had subscription 3 survived, its frame would come first.
  server.publish(2, 100, R"({"forearm":[]})");
  server.publish(1, 200, R"({"transforms":[]})");
  auto frame = c->read_binary();
  ASSERT_TRUE(frame);
  EXPECT_EQ(le(*frame, 1, 4), 4u);
  EXPECT_EQ(le(*frame, 5, 8), 200u);
}

TEST(FoxgloveServer, BadRequestsAreAnsweredWithAnErrorStatusAndTheConnectionGoesOn) {
  FoxgloveServer server(ephemeral());
  server.advertise(two_channels());
  auto c = connect_client(server);
  const std::vector<std::string> bad = {
      "{not json",
      R"(["op","subscribe"])",
      R"({"op":"fly"})",
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"unsubscribe","subscriptionIds":[42]})",
      R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
      R"({"op":"unsubscribe","subscriptionIds":[4294967297]})",
  };
  for (const std::string& text : bad) {
    c->send_text(text);
    const json status = read_json(*c);
    EXPECT_EQ(status["op"], "status") << text;
    EXPECT_EQ(status["level"], 2) << text;
    EXPECT_TRUE(status["message"].is_string() && !status["message"].get<std::string>().empty()) << text;
  }
  c->send_frame(0x2, std::string("\x01\x00\x00\x00", 4));
  EXPECT_EQ(read_json(*c)["level"], 2);
  // A duplicate subscription id is refused, the first one kept.
  subscribe(server, *c, 1, 1);
  c->send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  EXPECT_EQ(read_json(*c)["level"], 2);
  server.publish(1, 5, "{}");
  auto frame = c->read_binary();
  ASSERT_TRUE(frame);
  EXPECT_EQ(le(*frame, 1, 4), 1u);
  EXPECT_EQ(server.subscription_count(), 1u);
}

TEST(FoxgloveServer, AStalledClientLosesMessagesWhilePublishReturnsAndOthersAreServed) {
  ServerOptions o = ephemeral();
  o.client_queue_messages = 16;
  o.client_socket_bytes = 64 * 1024;
  FoxgloveServer server(o);
  server.advertise(two_channels());
  // Completes the handshake and subscribes, then never reads again.
  RawWsClient stalled(server.port(), 4096);
  stalled.handshake();
  stalled.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  ASSERT_TRUE(eventually([&] { return server.subscription_count() == 1; }));

  // 64 MiB in all: far beyond what the socket buffers, the socket layer bound and the queue can hold.
  const std::string payload = "\"" + std::string(16 * 1024, 'x') + "\"";
  const size_t n = 4096;
  size_t returned = 0;
  for (size_t i = 0; i < n; ++i) {
    server.publish(2, i, payload);
    ++returned;
  }
  EXPECT_EQ(returned, n);
  EXPECT_GE(server.dropped(), n / 2) << "dropped " << server.dropped() << " of " << n;
  EXPECT_LE(server.queued(), o.client_queue_messages);
  std::cout << "stalled client: " << server.dropped() << " of " << n << " messages dropped\n";

  // The I/O thread is not stuck behind the stalled client: a new client is served at once.
  auto healthy = connect_client(server);
  subscribe(server, *healthy, 9, 1);
  server.publish(1, 77, "{}");
  auto frame = healthy->read_binary();
  ASSERT_TRUE(frame);
  EXPECT_EQ(le(*frame, 5, 8), 77u);
  server.close();  // returns although the stalled client never completes a close handshake
}

// What a replay (haptel view) relies on: a late subscription gets its channel's latest message first.
TEST(FoxgloveServer, WithLatchLatestANewSubscriptionFirstGetsItsChannelsLatestMessage) {
  ServerOptions o = ephemeral();
  o.latch_latest = true;
  FoxgloveServer server(o);
  server.advertise(two_channels());
  server.publish(2, 5, R"({"forearm":[5]})");
  server.publish(2, 6, R"({"forearm":[6]})");
  server.publish(1, 4, R"({"tf":4})");
  auto c = connect_client(server);
  subscribe(server, *c, 3, 2);
  server.publish(2, 7, R"({"forearm":[7]})");
  for (const uint64_t t_ns : {6u, 7u}) {
    auto frame = c->read_binary();
    ASSERT_TRUE(frame);
    EXPECT_EQ(le(*frame, 1, 4), 3u);
    EXPECT_EQ(le(*frame, 5, 8), t_ns);
    EXPECT_EQ(frame->substr(13), R"({"forearm":[)" + std::to_string(t_ns) + "]}");
  }
  // Without the option a subscription gets only what is published after it.
  FoxgloveServer plain(ephemeral());
  plain.advertise(two_channels());
  plain.publish(2, 5, "{}");
  auto d = connect_client(plain);
  subscribe(plain, *d, 1, 2);
  plain.publish(2, 9, "{}");
  auto frame = d->read_binary();
  ASSERT_TRUE(frame);
  EXPECT_EQ(le(*frame, 5, 8), 9u);
}

// A publisher that waits for room loses nothing to a client that stops reading, and goes on once it reads.
TEST(FoxgloveServer, WaitForRoomHoldsAPublisherBackForAStalledClientAndNothingIsDropped) {
  ServerOptions o = ephemeral();
  o.client_queue_messages = 16;
  o.client_socket_bytes = 64 * 1024;
  FoxgloveServer server(o);
  server.advertise(two_channels());
  EXPECT_FALSE(server.wait_for_subscriber(std::chrono::milliseconds(20)));
  RawWsClient c(server.port(), 4096);
  c.handshake();
  c.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})");
  EXPECT_TRUE(server.wait_for_subscriber(std::chrono::seconds(10)));

  // Not reading: the buffers fill and then there is no room, however long one waits.
  const std::string payload = "\"" + std::string(16 * 1024, 'x') + "\"";
  uint64_t published = 0;
  while (server.wait_for_room(payload.size(), std::chrono::milliseconds(200))) {
    server.publish(2, published++, payload);
    ASSERT_LT(published, 100000u) << "the buffers of a client that never reads never fill";
  }
  EXPECT_GT(published, o.client_queue_messages);
  EXPECT_EQ(server.dropped(), 0u);

  // Reading again: as many more published, every one delivered, in order.
  const uint64_t total = 2 * published;
  std::vector<uint64_t> stamps;
  std::thread reader([&] {
    while (stamps.size() < total) {
      auto frame = c.read_binary(10000);
      if (!frame) return;
      stamps.push_back(le(*frame, 5, 8));
    }
  });
  for (uint64_t i = published; i < total; ++i) {
    ASSERT_TRUE(server.wait_for_room(payload.size(), std::chrono::seconds(10))) << "message " << i;
    server.publish(2, i, payload);
  }
  reader.join();
  ASSERT_EQ(stamps.size(), total);
  for (uint64_t i = 0; i < total; ++i) EXPECT_EQ(stamps[i], i);
  EXPECT_EQ(server.dropped(), 0u);
  std::cout << "a stalled client held the publisher back after " << published << " messages, none dropped\n";
}

TEST(FoxgloveServer, ServesTheBuiltInPageOverPlainHttp) {
  FoxgloveServer server(ephemeral());
  {
    RawWsClient c(server.port());
    const std::string page = c.http_get("/");
    EXPECT_NE(page.find("HTTP/1.1 200"), std::string::npos) << page.substr(0, 200);
    EXPECT_NE(page.find("Content-Type: text/html"), std::string::npos);
    EXPECT_NE(page.find("data-motor=\"fa_m1\""), std::string::npos);
    EXPECT_NE(page.find("app.js"), std::string::npos);
  }
  for (const char* asset : {"/app.js", "/scene3d.js", "/style.css"}) {
    RawWsClient c(server.port());
    const std::string reply = c.http_get(asset);
    EXPECT_NE(reply.find("HTTP/1.1 200"), std::string::npos) << asset;
  }
  {
    RawWsClient c(server.port());
    const std::string js = c.http_get("/app.js?v=1");
    EXPECT_NE(js.find("Content-Type: text/javascript"), std::string::npos);
    EXPECT_NE(js.find("foxglove.websocket.v1"), std::string::npos);
  }
  RawWsClient missing(server.port());
  EXPECT_NE(missing.http_get("/etc/passwd").find("HTTP/1.1 404"), std::string::npos);
}

TEST(FoxgloveServer, ViewAddressesAreParsedOrRefusedSayingWhy) {
  EXPECT_EQ(parse_view_address("").port, 8765);
  EXPECT_EQ(parse_view_address("").host, "127.0.0.1");
  const ServerOptions any = parse_view_address("0.0.0.0:9000");
  EXPECT_EQ(any.host, "0.0.0.0");
  EXPECT_EQ(any.port, 9000);
  EXPECT_EQ(parse_view_address("127.0.0.1:0").port, 0);
  EXPECT_EQ(parse_view_address("localhost:8000").host, "127.0.0.1");
  EXPECT_EQ(parse_view_address("[::1]:8000").host, "::1");
  for (const char* bad : {"8765", "127.0.0.1:", "127.0.0.1:65536", "127.0.0.1:-1", "robot.example:80", ":80",
                          "127.0.0.1:80x", "assets/configs/default.yaml"}) {
    try {
      parse_view_address(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace haptel::view
