#include "footing/live_view/protocol.hpp"

#include <nlohmann/json.hpp>

#include <cstring>
#include <limits>

namespace footing::live_view {

using nlohmann::json;

namespace {

void put_le(std::string& out, std::size_t at, std::uint64_t v, std::size_t bytes) noexcept {
  for (std::size_t i = 0; i < bytes; ++i) out[at + i] = static_cast<char>((v >> (8 * i)) & 0xFFU);
}

bool as_u32(const json& v, std::uint32_t& out) {
  if (!v.is_number_integer()) return false;
  if (v.is_number_unsigned()) {
    const auto u = v.get<std::uint64_t>();
    if (u > std::numeric_limits<std::uint32_t>::max()) return false;
    out = static_cast<std::uint32_t>(u);
    return true;
  }
  const auto i = v.get<std::int64_t>();
  if (i < 0 || i > std::numeric_limits<std::uint32_t>::max()) return false;
  out = static_cast<std::uint32_t>(i);
  return true;
}

ClientOp invalid(std::string why) {
  ClientOp op;
  op.kind = ClientOp::Kind::invalid;
  op.why = std::move(why);
  return op;
}

}  // namespace

std::string server_info_json(std::string_view name, std::string_view session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"supportedEncodings", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise_json(std::span<const ChannelInfo> channels) {
  json list = json::array();
  for (const ChannelInfo& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string status_json(int level, std::string_view message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump();
}

ClientOp parse_client_op(std::string_view text) {
  const json j = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return invalid("not JSON");
  if (!j.is_object()) return invalid("not a JSON object");
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) return invalid("no \"op\" string");
  const auto& op_name = op_it->get_ref<const std::string&>();
  ClientOp op;
  if (op_name == "subscribe") {
    const auto subs = j.find("subscriptions");
    if (subs == j.end() || !subs->is_array()) return invalid("subscribe: no \"subscriptions\" array");
    for (const json& s : *subs) {
      if (!s.is_object()) return invalid("subscribe: a subscription is not an object");
      std::uint32_t id = 0, channel = 0;
      if (!s.contains("id") || !as_u32(s["id"], id)) return invalid("subscribe: \"id\" is not a uint32");
      if (!s.contains("channelId") || !as_u32(s["channelId"], channel)) {
        return invalid("subscribe: \"channelId\" is not a uint32");
      }
      op.subscriptions.emplace_back(id, channel);
    }
    op.kind = ClientOp::Kind::subscribe;
    return op;
  }
  if (op_name == "unsubscribe") {
    const auto ids = j.find("subscriptionIds");
    if (ids == j.end() || !ids->is_array()) return invalid("unsubscribe: no \"subscriptionIds\" array");
    for (const json& s : *ids) {
      std::uint32_t id = 0;
      if (!as_u32(s, id)) return invalid("unsubscribe: a subscription id is not a uint32");
      op.unsubscriptions.push_back(id);
    }
    op.kind = ClientOp::Kind::unsubscribe;
    return op;
  }
  op.kind = ClientOp::Kind::unsupported;
  op.why = op_name;
  return op;
}

void frame_message_data(SubscriptionId subscription, std::uint64_t stamp_ns,
                        std::span<const std::byte> payload, std::string& out) {
  out.resize(kMessageDataHeaderBytes + payload.size());
  out[0] = static_cast<char>(kMessageDataOpcode);
  put_le(out, 1, subscription, 4);
  put_le(out, 5, stamp_ns, 8);
  if (!payload.empty()) std::memcpy(out.data() + kMessageDataHeaderBytes, payload.data(), payload.size());
}

void set_subscription_id(std::string& framed, SubscriptionId subscription) noexcept {
  if (framed.size() >= kMessageDataHeaderBytes) put_le(framed, 1, subscription, 4);
}

}  // namespace footing::live_view
