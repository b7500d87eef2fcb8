#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "footing/live_view/protocol.hpp"

using namespace footing::live_view;
using nlohmann::json;

TEST_CASE("serverInfo and advertise carry what Foxglove reads") {
  const json info = json::parse(server_info_json("footingd", "s1"));
  CHECK(info["op"] == "serverInfo");
  CHECK(info["name"] == "footingd");
  CHECK(info["capabilities"].is_array());
  CHECK(info["sessionId"] == "s1");

  const std::vector<ChannelInfo> channels{
      {1, "/health", "json", "footing.Health", "{\"type\":\"object\"}", "jsonschema"},
      {2, "/log", "json", "foxglove.Log", "{}", "jsonschema"}};
  const json adv = json::parse(advertise_json(channels));
  CHECK(adv["op"] == "advertise");
  REQUIRE(adv["channels"].size() == 2);
  CHECK(adv["channels"][0]["id"] == 1);
  CHECK(adv["channels"][0]["topic"] == "/health");
  CHECK(adv["channels"][0]["encoding"] == "json");
  CHECK(adv["channels"][0]["schemaName"] == "footing.Health");
  CHECK(adv["channels"][0]["schema"] == "{\"type\":\"object\"}");
  CHECK(adv["channels"][0]["schemaEncoding"] == "jsonschema");
  CHECK(adv["channels"][1]["schemaName"] == "foxglove.Log");

  const json st = json::parse(status_json(2, "no channel 9"));
  CHECK(st["op"] == "status");
  CHECK(st["level"] == 2);
  CHECK(st["message"] == "no channel 9");
}

TEST_CASE("subscribe and unsubscribe are decoded") {
  const ClientOp sub = parse_client_op(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":7,"channelId":1}]})");
  REQUIRE(sub.kind == ClientOp::Kind::subscribe);
  REQUIRE(sub.subscriptions.size() == 2);
  CHECK(sub.subscriptions[0] == std::pair<SubscriptionId, ChannelId>{0, 3});
  CHECK(sub.subscriptions[1] == std::pair<SubscriptionId, ChannelId>{7, 1});

  const ClientOp unsub = parse_client_op(R"({"op":"unsubscribe","subscriptionIds":[7,0]})");
  REQUIRE(unsub.kind == ClientOp::Kind::unsubscribe);
  CHECK(unsub.unsubscriptions == std::vector<SubscriptionId>{7, 0});
}

TEST_CASE("bad client messages are refused with a reason, unknown ops named") {
  CHECK(parse_client_op("{").kind == ClientOp::Kind::invalid);
  CHECK(parse_client_op("[1]").kind == ClientOp::Kind::invalid);
  CHECK(parse_client_op(R"({"op":1})").kind == ClientOp::Kind::invalid);
  const ClientOp neg = parse_client_op(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})");
  CHECK(neg.kind == ClientOp::Kind::invalid);
  CHECK(neg.why.find("\"id\"") != std::string::npos);
  CHECK(parse_client_op(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":4294967296}]})").kind ==
        ClientOp::Kind::invalid);
  CHECK(parse_client_op(R"({"op":"subscribe"})").kind == ClientOp::Kind::invalid);
  CHECK(parse_client_op(R"({"op":"unsubscribe","subscriptionIds":["a"]})").kind == ClientOp::Kind::invalid);
  const ClientOp adv = parse_client_op(R"({"op":"advertise","channels":[]})");
  CHECK(adv.kind == ClientOp::Kind::unsupported);
  CHECK(adv.why == "advertise");
}

TEST_CASE("Message Data is opcode 1, the subscription id and the stamp little-endian, then the payload") {
  const std::string payload = "{\"a\":1}";
  std::string out;
  frame_message_data(0x01020304U, 0x1122334455667788ULL,
                     std::as_bytes(std::span<const char>(payload.data(), payload.size())), out);
  REQUIRE(out.size() == kMessageDataHeaderBytes + payload.size());
  const std::string header("\x01\x04\x03\x02\x01\x88\x77\x66\x55\x44\x33\x22\x11", 13);
  CHECK(out.substr(0, 13) == header);
  CHECK(out.substr(13) == payload);
  set_subscription_id(out, 9);
  CHECK(out.substr(1, 4) == std::string("\x09\x00\x00\x00", 4));
  CHECK(out.substr(5) == header.substr(5) + payload);
}
