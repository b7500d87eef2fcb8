// websocketpp's asio server, wrapped (ws_endpoint.hpp). Built as C++17.
#include "ws_endpoint.hpp"

// -Wnull-dereference is decided after inlining, so it fires inside Boost.Asio's scheduler
// (boost/asio/detail/impl/scheduler.ipp) although that is a system header: off for this
// translation unit, which holds nothing but the wrapper.
#pragma GCC diagnostic ignored "-Wnull-dereference"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <map>
#include <string_view>

namespace footing::live_view::detail {

namespace {

using Server = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

// The value of query parameter `key` in a request target ("/?token=abc&x=1"), or "".
std::string query_value(const std::string& resource, std::string_view key) {
  const auto q = resource.find('?');
  if (q == std::string::npos) return {};
  std::string_view rest(resource);
  rest.remove_prefix(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view part = rest.substr(0, amp);
    if (part.size() > key.size() && part.substr(0, key.size()) == key && part[key.size()] == '=') {
      return std::string(part.substr(key.size() + 1));
    }
    if (amp == std::string_view::npos) break;
    rest.remove_prefix(amp + 1);
  }
  return {};
}

// Compares without stopping at the first difference, so the time taken does not say how
// much of a guessed token was right.
bool same_secret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

}  // namespace

struct WsEndpoint::Impl {
  Server server;
  EndpointOptions options;
  EndpointHandlers handlers;
  std::map<Hdl, ConnectionId, std::owner_less<Hdl>> ids;
  std::map<ConnectionId, Hdl> hdls;
  ConnectionId next_id = 1;
  std::uint16_t port = 0;

  Server::connection_ptr connection(ConnectionId id) const {
    const auto it = hdls.find(id);
    if (it == hdls.end()) return nullptr;
    websocketpp::lib::error_code ec;
    auto con = const_cast<Server&>(server).get_con_from_hdl(it->second, ec);
    return ec ? nullptr : con;
  }

  bool validate(Hdl hdl) {
    auto con = server.get_con_from_hdl(hdl);
    const auto& asked = con->get_requested_subprotocols();
    if (std::find(asked.begin(), asked.end(), options.subprotocol) == asked.end()) {
      con->set_status(websocketpp::http::status_code::bad_request);
      if (handlers.on_refused) handlers.on_refused(Refusal::no_subprotocol);
      return false;
    }
    if (!options.token.empty()) {
      std::string presented = query_value(con->get_resource(), "token");
      if (presented.empty()) {
        const std::string auth = con->get_request_header("Authorization");
        constexpr std::string_view bearer = "Bearer ";
        if (auth.size() > bearer.size() && auth.compare(0, bearer.size(), bearer) == 0) {
          presented = auth.substr(bearer.size());
        }
      }
      if (!same_secret(presented, options.token)) {
        con->set_status(websocketpp::http::status_code::unauthorized);
        if (handlers.on_refused) handlers.on_refused(Refusal::bad_token);
        return false;
      }
    }
    con->select_subprotocol(options.subprotocol);
    return true;
  }

  void arm_tick() {
    server.set_timer(static_cast<long>(options.tick_ms), [this](const websocketpp::lib::error_code& ec) {
      if (ec) return;  // cancelled: stopping
      if (handlers.on_tick) handlers.on_tick();
      arm_tick();
    });
  }
};

WsEndpoint::WsEndpoint() : impl_(std::make_unique<Impl>()) {}

WsEndpoint::~WsEndpoint() = default;

bool WsEndpoint::listen(const EndpointOptions& options, EndpointHandlers handlers, std::string& error) {
  Impl& m = *impl_;
  m.options = options;
  m.handlers = std::move(handlers);
  Server& s = m.server;
  // websocketpp writes its own log lines to stdout; footingd logs what matters itself.
  s.clear_access_channels(websocketpp::log::alevel::all);
  s.clear_error_channels(websocketpp::log::elevel::all);
  websocketpp::lib::error_code ec;
  s.init_asio(ec);
  if (ec) {
    error = "cannot set up the io loop: " + ec.message();
    return false;
  }
  s.set_reuse_addr(true);
  // On the listening socket: accepted connections inherit SO_SNDBUF (websocketpp's own
  // socket-init hook runs before the socket is open).
  s.set_tcp_pre_bind_handler([&m](Server::transport_type::acceptor_ptr acceptor) {
    if (m.options.send_buffer_bytes > 0) {
      boost::system::error_code e;
      acceptor->set_option(boost::asio::socket_base::send_buffer_size(m.options.send_buffer_bytes), e);
    }
    return websocketpp::lib::error_code();
  });
  s.set_validate_handler([&m](Hdl h) { return m.validate(h); });
  s.set_open_handler([&m](Hdl h) {
    const ConnectionId id = m.next_id++;
    m.ids[h] = id;
    m.hdls[id] = h;
    std::string remote;
    websocketpp::lib::error_code e;
    if (auto con = m.server.get_con_from_hdl(h, e); !e) remote = con->get_remote_endpoint();
    if (m.handlers.on_open) m.handlers.on_open(id, remote);
  });
  auto closed = [&m](Hdl h) {
    const auto it = m.ids.find(h);
    if (it == m.ids.end()) return;  // a refused handshake never opened
    const ConnectionId id = it->second;
    m.ids.erase(it);
    m.hdls.erase(id);
    if (m.handlers.on_close) m.handlers.on_close(id);
  };
  s.set_close_handler(closed);
  s.set_fail_handler(closed);
  s.set_message_handler([&m](Hdl h, Server::message_ptr msg) {
    const auto it = m.ids.find(h);
    if (it == m.ids.end()) return;
    if (msg->get_opcode() == websocketpp::frame::opcode::text) {
      if (m.handlers.on_text) m.handlers.on_text(it->second, msg->get_payload());
    } else if (m.handlers.on_binary) {
      m.handlers.on_binary(it->second);
    }
  });
  boost::system::error_code aec;  // asio's own calls report Boost's error codes
  const auto address = boost::asio::ip::make_address(options.bind_address, aec);
  const std::string where = options.bind_address + ":" + std::to_string(options.port);
  if (aec) {
    error = where + ": not a numeric address: " + aec.message();
    return false;
  }
  s.listen(boost::asio::ip::tcp::endpoint(address, options.port), ec);
  if (ec) {
    error = where + ": " + ec.message();
    return false;
  }
  const auto local = s.get_local_endpoint(aec);
  if (aec) {
    error = where + ": " + aec.message();
    return false;
  }
  m.port = local.port();
  s.start_accept(ec);
  if (ec) {
    error = where + ": cannot accept: " + ec.message();
    return false;
  }
  m.arm_tick();
  return true;
}

std::uint16_t WsEndpoint::port() const noexcept {
  return impl_->port;
}

void WsEndpoint::run() {
  impl_->server.run();
}

void WsEndpoint::stop() noexcept {
  impl_->server.stop();
}

bool WsEndpoint::send_text(ConnectionId id, const std::string& text) {
  auto con = impl_->connection(id);
  if (!con) return false;
  return !con->send(text, websocketpp::frame::opcode::text);
}

bool WsEndpoint::send_binary(ConnectionId id, const void* data, std::size_t size) {
  auto con = impl_->connection(id);
  if (!con) return false;
  return !con->send(data, size, websocketpp::frame::opcode::binary);
}

std::size_t WsEndpoint::buffered_bytes(ConnectionId id) const {
  auto con = impl_->connection(id);
  return con ? con->get_buffered_amount() : 0;
}

void WsEndpoint::close(ConnectionId id, const std::string& reason) {
  auto con = impl_->connection(id);
  if (!con) return;
  websocketpp::lib::error_code ec;
  con->close(websocketpp::close::status::policy_violation, reason, ec);
}

}  // namespace footing::live_view::detail
