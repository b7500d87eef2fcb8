// The Foxglove WebSocket protocol (`foxglove.websocket.v1`), the parts a publishing
// server speaks. Pure: text and bytes in, text, bytes and values out; no I/O.
//
//   server -> client, text:   serverInfo, advertise, status (JSON)
//   client -> server, text:   subscribe {"op":"subscribe","subscriptions":[{"id":S,"channelId":C}]}
//                             unsubscribe {"op":"unsubscribe","subscriptionIds":[S]}
//   server -> client, binary: Message Data: opcode 0x01, uint32 subscription id, uint64
//                             timestamp (ns), payload; little-endian (13-byte header)
//
// Allocates (JSON text); the server's thread is its only user.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace footing::live_view {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

using ChannelId = std::uint32_t;       // 1, 2, ... in the order channels were added
using SubscriptionId = std::uint32_t;  // chosen by the client

// What a channel advertises.
struct ChannelInfo {
  ChannelId id = 0;
  std::string topic;              // "/health"
  std::string encoding = "json";  // the payload's message encoding
  std::string schema_name;        // "foxglove.Log"
  std::string schema;             // the schema text (JSON Schema for json)
  std::string schema_encoding = "jsonschema";
};

std::string server_info_json(std::string_view name, std::string_view session_id);
std::string advertise_json(std::span<const ChannelInfo> channels);
// level: 0 info, 1 warning, 2 error.
std::string status_json(int level, std::string_view message);

// One client text message, decoded.
struct ClientOp {
  enum class Kind : std::uint8_t { subscribe, unsubscribe, unsupported, invalid };
  Kind kind = Kind::invalid;
  std::vector<std::pair<SubscriptionId, ChannelId>> subscriptions;  // subscribe
  std::vector<SubscriptionId> unsubscriptions;                      // unsubscribe
  std::string why;  // unsupported: the op's name; invalid: what is wrong
};

ClientOp parse_client_op(std::string_view text);

// Message Data in `out` (cleared first): the header, then the payload.
void frame_message_data(SubscriptionId subscription, std::uint64_t stamp_ns,
                        std::span<const std::byte> payload, std::string& out);
// Rewrites the subscription id of a framed message in place (one frame, many clients).
void set_subscription_id(std::string& framed, SubscriptionId subscription) noexcept;

}  // namespace footing::live_view
