// The live view's server (server.hpp): channels, their queues, and the server thread
// that speaks the protocol over the WebSocket endpoint (ws_endpoint.hpp).
#include "footing/live_view/server.hpp"

#include <pthread.h>
#include <unistd.h>

#include <map>
#include <utility>

#include "ws_endpoint.hpp"

namespace footing::live_view {

struct Server::Channel {
  Channel(ChannelInfo i, Encoder e, std::size_t capacity, std::size_t max_bytes)
      : info(std::move(i)), encode(std::move(e)), queue(capacity, max_bytes) {}
  ChannelInfo info;
  Encoder encode;
  ChannelQueue queue;
  // What became of its drained messages (the server's thread writes, anyone reads).
  std::atomic<std::uint64_t> sent{0}, dropped_slow{0}, encode_errors{0};
};

// Everything the server's thread owns, plus the counters others read.
struct Server::Session {
  struct Client {
    std::map<SubscriptionId, ChannelId> subscriptions;
    std::size_t stats_index = 0;  // into stats
  };

  detail::WsEndpoint endpoint;
  ServerOptions options;
  std::vector<std::unique_ptr<Channel>>* channels = nullptr;
  std::map<detail::ConnectionId, Client> clients;
  std::string info_text, advertise_text;
  std::string payload, frame;  // scratch, reused for every message

  mutable std::mutex stats_mutex;
  std::vector<ClientStats> stats;  // guarded by stats_mutex

  std::atomic<std::uint64_t> connected{0}, accepted{0}, refused_token{0}, refused_subprotocol{0}, sent{0},
      dropped_slow{0}, client_errors{0}, encode_errors{0};

  ClientStats& stat(const Client& c) { return stats[c.stats_index]; }

  void on_open(detail::ConnectionId id, const std::string& remote) {
    Client c;
    {
      std::lock_guard lock(stats_mutex);
      c.stats_index = stats.size();
      stats.push_back({.id = id, .remote = remote, .open = true});
    }
    clients.emplace(id, std::move(c));
    connected.fetch_add(1, std::memory_order_relaxed);
    accepted.fetch_add(1, std::memory_order_relaxed);
    (void)endpoint.send_text(id, info_text);
    (void)endpoint.send_text(id, advertise_text);
  }

  void on_close(detail::ConnectionId id) {
    const auto it = clients.find(id);
    if (it == clients.end()) return;
    {
      std::lock_guard lock(stats_mutex);
      stat(it->second).open = false;
    }
    clients.erase(it);
    connected.fetch_sub(1, std::memory_order_relaxed);
  }

  void client_error(detail::ConnectionId id, const std::string& why) {
    client_errors.fetch_add(1, std::memory_order_relaxed);
    (void)endpoint.send_text(id, status_json(2, why));
  }

  void on_text(detail::ConnectionId id, const std::string& text) {
    const auto it = clients.find(id);
    if (it == clients.end()) return;
    Client& c = it->second;
    ClientOp op = parse_client_op(text);
    switch (op.kind) {
      case ClientOp::Kind::subscribe:
        for (const auto& [sub, channel] : op.subscriptions) {
          if (channel == 0 || channel > channels->size()) {
            client_error(id, "subscribe: no channel " + std::to_string(channel));
            continue;
          }
          c.subscriptions[sub] = channel;
        }
        break;
      case ClientOp::Kind::unsubscribe:
        for (SubscriptionId sub : op.unsubscriptions) c.subscriptions.erase(sub);
        break;
      case ClientOp::Kind::unsupported: client_error(id, "unsupported op \"" + op.why + "\""); break;
      case ClientOp::Kind::invalid: client_error(id, op.why); break;
    }
    std::lock_guard lock(stats_mutex);
    stat(c).subscriptions = c.subscriptions.size();
  }

  // Every queued message of every channel, to every subscription of it.
  void drain() {
    for (auto& ch : *channels) {
      const ChannelId channel_id = ch->info.id;
      ch->queue.drain([&](Nanoseconds stamp_ns, std::span<const std::byte> raw) {
        bool wanted = false;
        for (const auto& [id, c] : clients) {
          for (const auto& [sub, chan] : c.subscriptions) wanted = wanted || chan == channel_id;
        }
        if (!wanted) return;  // nobody listens: not encoded, not sent
        std::span<const std::byte> body = raw;
        if (ch->encode) {
          payload.clear();
          if (!ch->encode(stamp_ns, raw, payload)) {
            encode_errors.fetch_add(1, std::memory_order_relaxed);
            ch->encode_errors.fetch_add(1, std::memory_order_relaxed);
            return;
          }
          body = std::as_bytes(std::span<const char>(payload.data(), payload.size()));
        }
        frame_message_data(0, static_cast<std::uint64_t>(stamp_ns), body, frame);
        for (auto& [id, c] : clients) {
          for (const auto& [sub, chan] : c.subscriptions) {
            if (chan != channel_id) continue;
            const bool full = endpoint.buffered_bytes(id) + frame.size() > options.client_buffer_bytes;
            set_subscription_id(frame, sub);
            const bool ok = !full && endpoint.send_binary(id, frame.data(), frame.size());
            std::lock_guard lock(stats_mutex);
            if (ok) {
              ++stat(c).sent;
              sent.fetch_add(1, std::memory_order_relaxed);
              ch->sent.fetch_add(1, std::memory_order_relaxed);
            } else {
              ++stat(c).dropped;
              dropped_slow.fetch_add(1, std::memory_order_relaxed);
              ch->dropped_slow.fetch_add(1, std::memory_order_relaxed);
            }
          }
        }
      });
    }
  }
};

Server::Server() = default;

Server::~Server() {
  stop();
}

ChannelId Server::add_channel(ChannelSpec spec) {
  if (session_) return 0;
  const auto id = static_cast<ChannelId>(channels_.size() + 1);
  ChannelInfo info{id,
                   std::move(spec.topic),
                   std::move(spec.encoding),
                   std::move(spec.schema_name),
                   std::move(spec.schema),
                   std::move(spec.schema_encoding)};
  channels_.push_back(std::make_unique<Channel>(std::move(info), std::move(spec.encode), spec.queue_capacity,
                                                spec.max_message_bytes));
  return id;
}

Detailed<void> Server::start(const ServerOptions& options) {
  if (session_) return fail(Error::invalid_argument, "the live view is already started");
  auto s = std::make_unique<Session>();
  s->options = options;
  s->channels = &channels_;
  std::vector<ChannelInfo> infos;
  for (const auto& ch : channels_) infos.push_back(ch->info);
  s->advertise_text = advertise_json(infos);
  Session* p = s.get();
  detail::EndpointHandlers handlers;
  handlers.on_open = [p](detail::ConnectionId id, const std::string& remote) { p->on_open(id, remote); };
  handlers.on_close = [p](detail::ConnectionId id) { p->on_close(id); };
  handlers.on_text = [p](detail::ConnectionId id, const std::string& text) { p->on_text(id, text); };
  handlers.on_binary = [p](detail::ConnectionId id) {
    p->client_error(id, "binary client messages are not served");
  };
  handlers.on_refused = [p](detail::Refusal r) {
    (r == detail::Refusal::bad_token ? p->refused_token : p->refused_subprotocol)
        .fetch_add(1, std::memory_order_relaxed);
  };
  handlers.on_tick = [p] { p->drain(); };
  detail::EndpointOptions eo;
  eo.bind_address = options.bind_address;
  eo.port = options.port;
  eo.token = options.token;
  eo.subprotocol = std::string(kSubprotocol);
  eo.send_buffer_bytes = options.socket_send_buffer_bytes;
  eo.tick_ms = options.drain_period_ms == 0 ? 1 : options.drain_period_ms;
  std::string error;
  if (!s->endpoint.listen(eo, std::move(handlers), error)) {
    return fail(Error::io_error, "live view: cannot listen on " + error);
  }
  port_ = s->endpoint.port();
  s->info_text = server_info_json(options.name, std::to_string(port_) + "-" + std::to_string(::getpid()));
  session_ = std::move(s);
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([p] {
    (void)::pthread_setname_np(::pthread_self(), "footing-live");
    p->endpoint.run();
  });
  return {};
}

void Server::stop() noexcept {
  if (!session_) return;
  session_->endpoint.stop();
  if (thread_.joinable()) thread_.join();
  running_.store(false, std::memory_order_release);
}

bool Server::publish(ChannelId id, Nanoseconds stamp_ns, std::span<const std::byte> bytes) noexcept {
  if (id == 0 || id > channels_.size()) {
    unknown_channel_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  return channels_[id - 1]->queue.publish(stamp_ns, bytes);
}

ServerCounters Server::counters() const noexcept {
  ServerCounters c;
  for (const auto& ch : channels_) c.dropped_queue += ch->queue.counters().dropped();
  c.dropped_queue += unknown_channel_.load(std::memory_order_relaxed);
  if (!session_) return c;
  const Session& s = *session_;
  constexpr auto r = std::memory_order_relaxed;
  c.clients_connected = s.connected.load(r);
  c.clients_accepted = s.accepted.load(r);
  c.refused_token = s.refused_token.load(r);
  c.refused_subprotocol = s.refused_subprotocol.load(r);
  c.messages_sent = s.sent.load(r);
  c.dropped_slow_client = s.dropped_slow.load(r);
  c.client_errors = s.client_errors.load(r);
  c.encode_errors = s.encode_errors.load(r);
  return c;
}

ChannelQueueCounters Server::channel_counters(ChannelId id) const noexcept {
  if (id == 0 || id > channels_.size()) return {};
  return channels_[id - 1]->queue.counters();
}

ChannelDelivery Server::channel_delivery(ChannelId id) const noexcept {
  if (id == 0 || id > channels_.size()) return {};
  const Channel& c = *channels_[id - 1];
  constexpr auto r = std::memory_order_relaxed;
  return {c.sent.load(r), c.dropped_slow.load(r), c.encode_errors.load(r)};
}

std::vector<ClientStats> Server::clients() const {
  if (!session_) return {};
  std::lock_guard lock(session_->stats_mutex);
  return session_->stats;
}

}  // namespace footing::live_view
