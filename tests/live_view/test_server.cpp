// The live view's server on real sockets: handshake, advertise, subscribe, framing, the
// stuck viewer, the token. The raw-socket client (ws_test_client.hpp) plays the viewer.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "eventually.hpp"
#include "footing/live_view/server.hpp"
#include "ws_test_client.hpp"

using namespace footing::live_view;
using footing::Nanoseconds;
using nlohmann::json;
using test::Frame;
using test::TestClient;

using footing::test::eventually;

namespace {

std::span<const std::byte> bytes_of(const std::string& s) {
  return std::as_bytes(std::span<const char>(s.data(), s.size()));
}

ServerOptions any_port() {
  ServerOptions o;
  o.port = 0;
  o.drain_period_ms = 1;
  return o;
}

ChannelSpec spec(std::string topic, std::string schema_name) {
  ChannelSpec s;
  s.topic = std::move(topic);
  s.schema_name = std::move(schema_name);
  s.schema = R"({"type":"object"})";
  return s;
}

// Connects, reads serverInfo and advertise; returns the advertise message.
json open_client(TestClient& c, std::uint16_t port, TestClient::Options o = {}) {
  REQUIRE(c.connect(port, o) == 101);
  Frame f;
  REQUIRE(c.read(f));
  REQUIRE(f.opcode == 1);
  REQUIRE(json::parse(f.payload)["op"] == "serverInfo");
  REQUIRE(c.read(f));
  REQUIRE(f.opcode == 1);
  json adv = json::parse(f.payload);
  REQUIRE(adv["op"] == "advertise");
  return adv;
}

void subscribe(TestClient& c, Server& server, std::size_t client_index, SubscriptionId sub, ChannelId channel,
               std::size_t subscriptions_after) {
  REQUIRE(c.send_text(
      json{{"op", "subscribe"}, {"subscriptions", {{{"id", sub}, {"channelId", channel}}}}}.dump()));
  REQUIRE(eventually([&] {
    const auto cl = server.clients();
    return cl.size() > client_index && cl[client_index].subscriptions == subscriptions_after;
  }));
}

std::uint64_t le(const std::string& s, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i)
    v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(s[at + i])) << (8 * i);
  return v;
}

}  // namespace

TEST_CASE("the handshake selects foxglove.websocket.v1; serverInfo, then advertise with every channel") {
  Server server;
  const ChannelId health = server.add_channel(spec("/health", "footing.Health"));
  const ChannelId log = server.add_channel(spec("/log", "foxglove.Log"));
  CHECK(health == 1);
  CHECK(log == 2);
  REQUIRE(server.start(any_port()));
  CHECK(server.add_channel(spec("/late", "x")) == 0);  // the set is fixed at start
  TestClient c;
  const json adv = open_client(c, server.port());
  CHECK(c.response_headers().find("Sec-WebSocket-Protocol: foxglove.websocket.v1") != std::string::npos);
  REQUIRE(adv["channels"].size() == 2);
  CHECK(adv["channels"][0]["id"] == health);
  CHECK(adv["channels"][0]["topic"] == "/health");
  CHECK(adv["channels"][1]["schemaName"] == "foxglove.Log");
  CHECK(eventually([&] { return server.counters().clients_connected == 1; }));
}

TEST_CASE("a subscribed client receives Message Data frames with its subscription id, stamp and payload") {
  Server server;
  const ChannelId a = server.add_channel(spec("/a", "A"));
  ChannelSpec encoded = spec("/b", "B");
  encoded.encode = [](Nanoseconds t, std::span<const std::byte> raw, std::string& out) {
    out = "{\"t\":" + std::to_string(t) + ",\"n\":" + std::to_string(raw.size()) + "}";
    return true;
  };
  const ChannelId b = server.add_channel(std::move(encoded));
  REQUIRE(server.start(any_port()));
  TestClient c;
  (void)open_client(c, server.port());
  subscribe(c, server, 0, 42, a, 1);
  subscribe(c, server, 0, 43, b, 2);

  REQUIRE(server.publish(a, 1000, bytes_of("{\"x\":1}")));
  REQUIRE(server.publish(a, 2000, bytes_of("{\"x\":2}")));
  REQUIRE(server.publish(b, 3000, bytes_of("raw!")));
  Frame f;
  for (const auto& [sub, stamp, payload] :
       {std::tuple<std::uint32_t, std::uint64_t, std::string>{42, 1000, "{\"x\":1}"},
        {42, 2000, "{\"x\":2}"},
        {43, 3000, "{\"t\":3000,\"n\":4}"}}) {
    REQUIRE(c.read(f));
    REQUIRE(f.opcode == 2);
    REQUIRE(f.payload.size() == kMessageDataHeaderBytes + payload.size());
    CHECK(static_cast<std::uint8_t>(f.payload[0]) == kMessageDataOpcode);
    CHECK(le(f.payload, 1, 4) == sub);
    CHECK(le(f.payload, 5, 8) == stamp);
    CHECK(f.payload.substr(kMessageDataHeaderBytes) == payload);
  }

  // Unsubscribed from a: a's next message is not sent, b's (published after it) is the
  // next frame (the server drains channels in publication order within each pass).
  REQUIRE(c.send_text(R"({"op":"unsubscribe","subscriptionIds":[42]})"));
  REQUIRE(eventually([&] { return server.clients()[0].subscriptions == 1; }));
  REQUIRE(server.publish(a, 4000, bytes_of("{\"x\":4}")));
  REQUIRE(server.publish(b, 5000, bytes_of("r")));
  REQUIRE(c.read(f));
  CHECK(le(f.payload, 1, 4) == 43);
  CHECK(le(f.payload, 5, 8) == 5000);
  CHECK(eventually([&] { return server.counters().messages_sent == 4; }));
  CHECK(server.clients()[0].sent == 4);
}

TEST_CASE("a bad subscription gets an error status and is counted") {
  Server server;
  (void)server.add_channel(spec("/a", "A"));
  REQUIRE(server.start(any_port()));
  TestClient c;
  (void)open_client(c, server.port());
  REQUIRE(c.send_text(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})"));
  Frame f;
  REQUIRE(c.read(f));
  const json st = json::parse(f.payload);
  CHECK(st["op"] == "status");
  CHECK(st["level"] == 2);
  CHECK(st["message"].get<std::string>().find("99") != std::string::npos);
  REQUIRE(c.send_text("not json"));
  REQUIRE(c.read(f));
  CHECK(json::parse(f.payload)["op"] == "status");
  CHECK(server.counters().client_errors == 2);
}

TEST_CASE("a client that never reads costs its own messages, counted; publish never waits") {
  Server server;
  ChannelSpec big = spec("/big", "Big");
  big.max_message_bytes = 16 * 1024;
  big.queue_capacity = 4;
  const ChannelId ch = server.add_channel(std::move(big));
  const ChannelId quiet = server.add_channel(spec("/quiet", "Quiet"));  // nothing published
  ServerOptions o = any_port();
  o.client_buffer_bytes = 64 * 1024;
  REQUIRE(server.start(o));

  TestClient stuck;
  TestClient::Options small;
  small.receive_buffer_bytes = 4096;
  (void)open_client(stuck, server.port(), small);
  subscribe(stuck, server, 0, 1, ch, 1);
  // From here on the client reads nothing. The socket buffers fill, then websocketpp's
  // own buffer reaches client_buffer_bytes, and the server drops that client's messages.
  const std::string msg(16 * 1024, 'p');
  std::uint64_t published = 0, refused = 0;
  for (int i = 0; i < 200000 && server.counters().dropped_slow_client == 0; ++i) {
    if (server.publish(ch, i, bytes_of(msg))) {
      ++published;
    } else {
      ++refused;  // the queue was full: the server's thread had not drained yet
      std::this_thread::yield();
    }
  }
  const ServerCounters c = server.counters();
  CHECK(c.dropped_slow_client > 0);
  const auto clients = server.clients();
  REQUIRE(clients.size() == 1);
  CHECK(clients[0].dropped == c.dropped_slow_client);
  CHECK(clients[0].sent + clients[0].dropped <= published);
  CHECK(server.channel_counters(ch).dropped_full == refused);
  CHECK(c.dropped_queue == refused);
  // Per channel: the drops are the channel's that had them, none elsewhere.
  const ChannelDelivery d = server.channel_delivery(ch);
  CHECK(d.dropped_slow_client == c.dropped_slow_client);
  CHECK(d.sent == clients[0].sent);
  CHECK(d.encode_errors == 0);
  CHECK(server.channel_delivery(quiet).dropped_slow_client == 0);
  CHECK(server.channel_delivery(quiet).sent == 0);
  CHECK(server.channel_delivery(99).sent == 0);  // unknown id: zeros

  // A second client that reads still gets what is published after it subscribed.
  TestClient reader;
  (void)open_client(reader, server.port());
  subscribe(reader, server, 1, 5, ch, 1);
  const std::string last = "last";
  REQUIRE(eventually([&] { return server.publish(ch, 123456789, bytes_of(last)); }));
  Frame f;
  do {
    REQUIRE(reader.read(f));
  } while (f.payload.substr(kMessageDataHeaderBytes) != last);
  CHECK(le(f.payload, 1, 4) == 5);
  CHECK(server.clients()[1].dropped == 0);
}

TEST_CASE("with a token, a client that does not present it is refused with 401") {
  Server server;
  (void)server.add_channel(spec("/a", "A"));
  ServerOptions o = any_port();
  o.token = "s3cret";
  REQUIRE(server.start(o));
  {
    TestClient c;
    CHECK(c.connect(server.port(), {}) == 401);
  }
  {
    TestClient c;
    TestClient::Options wrong;
    wrong.target = "/?token=s3cre";
    CHECK(c.connect(server.port(), wrong) == 401);
  }
  {
    TestClient c;
    TestClient::Options bearer;
    bearer.extra_headers = "Authorization: Bearer wrong\r\n";
    CHECK(c.connect(server.port(), bearer) == 401);
  }
  CHECK(server.counters().refused_token == 3);
  CHECK(server.counters().clients_accepted == 0);
  {
    TestClient c;
    TestClient::Options query;
    query.target = "/?x=1&token=s3cret";
    (void)open_client(c, server.port(), query);
  }
  {
    TestClient c;
    TestClient::Options bearer;
    bearer.extra_headers = "Authorization: Bearer s3cret\r\n";
    (void)open_client(c, server.port(), bearer);
  }
  CHECK(server.counters().clients_accepted == 2);
}

TEST_CASE("a client that does not ask for foxglove.websocket.v1 is refused with 400") {
  Server server;
  REQUIRE(server.start(any_port()));
  TestClient c;
  TestClient::Options none;
  none.subprotocol = "";
  CHECK(c.connect(server.port(), none) == 400);
  CHECK(server.counters().refused_subprotocol == 1);
}

TEST_CASE("a port in use is refused at start, naming the address") {
  Server first;
  REQUIRE(first.start(any_port()));
  Server second;
  ServerOptions o = any_port();
  o.port = first.port();
  const auto s = second.start(o);
  REQUIRE_FALSE(s);
  CHECK(s.error().code == footing::Error::io_error);
  CHECK(s.error().message.find("127.0.0.1:" + std::to_string(first.port())) != std::string::npos);
  Server bad;
  ServerOptions name = any_port();
  name.bind_address = "localhost";
  const auto n = bad.start(name);
  REQUIRE_FALSE(n);
  CHECK(n.error().message.find("not a numeric address") != std::string::npos);
}

TEST_CASE("publish on an unknown channel is refused and counted; stop is idempotent") {
  Server server;
  const ChannelId a = server.add_channel(spec("/a", "A"));
  CHECK_FALSE(server.publish(a + 1, 1, bytes_of("x")));
  CHECK_FALSE(server.publish(0, 1, bytes_of("x")));
  CHECK(server.counters().dropped_queue == 2);
  REQUIRE(server.start(any_port()));
  CHECK(server.running());
  server.stop();
  server.stop();
  CHECK_FALSE(server.running());
}
