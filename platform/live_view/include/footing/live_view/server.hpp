// footingd's live view: a Foxglove WebSocket server (`foxglove.websocket.v1`,
// docs/live_view.md). Any producer publishes on a channel it added; a viewer (Foxglove,
// or @foxglove/ws-protocol's client) subscribes and receives.
//
//   live_view::Server server;
//   const ChannelId health = server.add_channel({.topic = "/health", .schema_name = "footing.Health",
//                                               .schema = kHealthSchema});
//   if (auto s = server.start({.port = 8765}); !s) { ... s.error().message ... }
//   server.publish(health, stamp_ns, bytes);   // from any thread, never blocks
//
// Threads. add_channel() and start() at start-up (they allocate). publish() from any
// thread, real-time safe: it copies the bytes into the channel's bounded queue (capacity
// and largest message fixed by add_channel) and returns; a full queue drops the message
// and counts it. The server's own thread ("footing-live") drains the queues every
// drain_period_ms, runs the channel's encoder (if any) on the raw bytes, and sends one
// Message Data frame per subscription. It never waits for a client: a client whose unsent
// bytes exceed client_buffer_bytes misses the message, counted for that client and in
// ServerCounters::dropped_slow_client, so a slow or stuck viewer costs its own messages,
// never the publisher's time.
//
// Security: binds bind_address (127.0.0.1 by default: reach it over an SSH tunnel); with
// a non-empty token, a handshake that does not present it (query `?token=` or header
// `Authorization: Bearer`) is refused with HTTP 401, and one that does not ask for the
// subprotocol with 400.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "footing/core/clock.hpp"
#include "footing/core/detailed_error.hpp"
#include "footing/live_view/channel_queue.hpp"
#include "footing/live_view/protocol.hpp"

namespace footing::live_view {

// Turns a channel's raw published bytes into the payload sent (e.g. a POD snapshot into
// JSON), on the server's thread, so the publisher pays only for a copy. false: the
// message is not sent (counted as an encode error).
using Encoder = std::function<bool(Nanoseconds stamp_ns, std::span<const std::byte> raw, std::string& out)>;

struct ChannelSpec {
  std::string topic;
  std::string encoding = "json";
  std::string schema_name;
  std::string schema;  // JSON Schema text for json
  std::string schema_encoding = "jsonschema";
  std::size_t queue_capacity = 8;        // messages waiting for the server's thread
  std::size_t max_message_bytes = 4096;  // the largest raw message publish() accepts
  Encoder encode;                        // empty: the raw bytes are the payload
};

struct ServerOptions {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8765;                  // 0: any free port (port() says which)
  std::string token;                          // empty: no token needed
  std::size_t client_buffer_bytes = 1 << 20;  // unsent bytes per client before its messages drop
  // The kernel's send buffer per client (SO_SNDBUF; Linux doubles it): with
  // client_buffer_bytes, what a stuck viewer can hold before its messages drop.
  int socket_send_buffer_bytes = 128 * 1024;
  unsigned drain_period_ms = 10;
  std::string name = "footingd";  // serverInfo's name
};

struct ServerCounters {
  std::uint64_t clients_connected = 0;  // open now
  std::uint64_t clients_accepted = 0;   // since start
  std::uint64_t refused_token = 0;      // handshakes without the right token
  std::uint64_t refused_subprotocol = 0;
  std::uint64_t messages_sent = 0;        // Message Data frames handed to a client
  std::uint64_t dropped_slow_client = 0;  // frames a client missed: its buffer was full
  std::uint64_t dropped_queue = 0;        // published messages refused by a full (or contended) queue
  std::uint64_t client_errors = 0;        // malformed or unsupported client messages
  std::uint64_t encode_errors = 0;
};

// One channel's drained messages: sent to a subscription, or dropped for a slow viewer
// (per subscription, as ServerCounters counts them), or not encodable.
struct ChannelDelivery {
  std::uint64_t sent = 0;
  std::uint64_t dropped_slow_client = 0;
  std::uint64_t encode_errors = 0;
};

struct ClientStats {
  std::uint64_t id = 0;
  std::string remote;
  std::size_t subscriptions = 0;
  std::uint64_t sent = 0;
  std::uint64_t dropped = 0;  // frames this client missed (slow or stuck)
  bool open = false;          // false: closed (kept so the stop summary counts it)
};

class Server {
 public:
  Server();
  ~Server();  // stop()
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Before start(): adds a channel and returns its id (1, 2, ...); 0 after start().
  ChannelId add_channel(ChannelSpec spec);
  // Binds, listens and starts the server's thread. Error::io_error naming the address when
  // the port cannot be bound; Error::invalid_argument when started twice.
  Detailed<void> start(const ServerOptions& options);
  // Stops the thread and drops the clients. Idempotent.
  void stop() noexcept;

  // Copies one message into channel `id`'s queue. true: queued; false: dropped (unknown
  // channel, queue full, larger than max_message_bytes), counted. Never blocks, never
  // allocates. Queued while nobody subscribes, a message is drained and not sent.
  bool publish(ChannelId id, Nanoseconds stamp_ns, std::span<const std::byte> bytes) noexcept;

  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  [[nodiscard]] ServerCounters counters() const noexcept;
  // The queue's counters of one channel (zeros for an unknown id).
  [[nodiscard]] ChannelQueueCounters channel_counters(ChannelId id) const noexcept;
  // What the server's thread did with channel `id`'s messages (zeros for an unknown id).
  [[nodiscard]] ChannelDelivery channel_delivery(ChannelId id) const noexcept;
  [[nodiscard]] std::size_t channel_count() const noexcept { return channels_.size(); }
  // Every client since start (open and closed). Takes a lock the server's thread holds
  // briefly; not for the real-time loop.
  [[nodiscard]] std::vector<ClientStats> clients() const;

 private:
  struct Channel;
  struct Session;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::unique_ptr<Session> session_;  // the server thread's state
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::uint16_t port_ = 0;
  std::atomic<std::uint64_t> unknown_channel_{0};
};

}  // namespace footing::live_view
