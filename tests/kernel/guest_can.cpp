// SocketCAN driver tests against the kernel's vcan and slcan drivers, inside the test VM
// (tests/kernel/guest-init creates vcan0 and vcan1 with the CAN FD MTU).
#include <catch2/catch.hpp>
#include <linux/can/error.h>
#include <net/if.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "footing/hal/socketcan/socketcan_bus.hpp"
#include "footing/platform/candump_log.hpp"
#include "guest_support.hpp"

using footing::Error;
using footing::kNsPerMs;
using footing::hal::CanBusState;
using footing::hal::CanFrame;
using footing::hal::SocketCanBus;
using footing::hal::SocketCanConfig;

namespace {

SocketCanConfig on(const char* iface) {
  SocketCanConfig c;
  c.interface = iface;
  return c;
}

CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  for (auto b : bytes) f.data[f.len++] = b;
  return f;
}

// The next frame within 1 s; fails the test if there is none.
CanFrame next(SocketCanBus& bus) {
  CanFrame f;
  auto got = bus.receive(f, 1000 * kNsPerMs);
  REQUIRE(got.has_value());
  REQUIRE(*got);
  return f;
}

}  // namespace

TEST_CASE("a frame goes round trip on vcan0 with a kernel stamp on the monotonic clock") {
  SocketCanBus tx(on("vcan0"));
  SocketCanBus rx(on("vcan0"));
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  const auto before_ns = guest::mono_ns();
  REQUIRE(tx.send(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF})));
  const auto after_ns = guest::mono_ns();
  const CanFrame f = next(rx);
  CHECK(f.id == 0x123);
  CHECK_FALSE(f.extended);
  CHECK_FALSE(f.error_frame);
  REQUIRE(f.len == 4);
  CHECK(f.data[0] == 0xDE);
  CHECK(f.data[3] == 0xEF);
  // vcan delivers inside send(): the kernel stamp lies between the two readings (the
  // realtime -> monotonic conversion may add a few microseconds of jitter).
  // (A wrong conversion is off by the realtime epoch or the boot time: decades or seconds.)
  CHECK(f.stamp_ns >= before_ns - 20 * kNsPerMs);
  CHECK(f.stamp_ns <= after_ns + 20 * kNsPerMs);
  CHECK(tx.counters().tx_ok == 1);
  CHECK(rx.counters().rx_ok == 1);

  REQUIRE(tx.send(frame(0x1ABCDE01, {1, 2, 3, 4, 5, 6, 7, 8}, true)));
  const CanFrame e = next(rx);
  CHECK(e.extended);
  CHECK(e.id == 0x1ABCDE01);
  CHECK(e.len == 8);
  CHECK(e.stamp_ns >= f.stamp_ns);

  CanFrame none;
  auto got = rx.receive(none, 0);
  REQUIRE(got.has_value());
  CHECK_FALSE(*got);  // nothing more: "no data" is not an error
}

TEST_CASE("an unknown interface is reported as not connected") {
  SocketCanBus bus(on("nosuchcan0"));
  auto st = bus.open();
  REQUIRE_FALSE(st);
  CHECK(st.error() == Error::not_connected);
  SocketCanBus too_long(on("an_interface_name_too_long"));
  CHECK(too_long.open().error() == Error::invalid_argument);
}

TEST_CASE("kernel receive filters pass only matching ids") {
  SocketCanBus tx(on("vcan0"));
  auto cfg = on("vcan0");
  cfg.filters = {{0x100, 0x700, false, false}, {0x18FF0000, 0x1FFF0000, true, false}};
  SocketCanBus rx(cfg);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  REQUIRE(tx.send(frame(0x223, {1})));             // blocked: 0x2xx
  REQUIRE(tx.send(frame(0x123, {2})));             // passes
  REQUIRE(tx.send(frame(0x00000123, {3}, true)));  // blocked: 29-bit id, 11-bit filter
  REQUIRE(tx.send(frame(0x18FF1234, {4}, true)));  // passes the 29-bit filter
  REQUIRE(tx.send(frame(0x1FF, {5})));             // passes
  CHECK(next(rx).data[0] == 2);
  CHECK(next(rx).data[0] == 4);
  CHECK(next(rx).data[0] == 5);
  CanFrame none;
  CHECK_FALSE(*rx.receive(none, 0));

  auto inv = on("vcan0");
  inv.filters = {{0x123, 0x7FF, false, true}};
  SocketCanBus rx_inv(inv);
  REQUIRE(rx_inv.open());
  REQUIRE(tx.send(frame(0x123, {6})));
  REQUIRE(tx.send(frame(0x124, {7})));
  CHECK(next(rx_inv).data[0] == 7);
}

TEST_CASE("error frames drive the bus state: bus-off and its recovery are counted") {
  // vcan has no controller, so the error frames a real controller would raise are sent
  // by a second socket; the kernel routes them to error-frame subscribers only.
  SocketCanBus tx(on("vcan0"));
  SocketCanBus rx(on("vcan0"));
  auto quiet_cfg = on("vcan0");
  quiet_cfg.receive_error_frames = false;
  SocketCanBus quiet(quiet_cfg);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  REQUIRE(quiet.open());

  CanFrame warn;
  warn.error_frame = true;
  warn.id = CAN_ERR_CRTL;
  warn.len = CAN_ERR_DLC;
  warn.data[1] = CAN_ERR_CRTL_TX_WARNING;
  REQUIRE(tx.send(warn));
  CanFrame f = next(rx);
  CHECK(f.error_frame);
  CHECK(f.id == CAN_ERR_CRTL);
  CHECK(rx.state() == CanBusState::error_warning);

  CanFrame off;
  off.error_frame = true;
  off.id = CAN_ERR_BUSOFF;
  off.len = CAN_ERR_DLC;
  REQUIRE(tx.send(off));
  CHECK(next(rx).error_frame);
  CHECK(rx.state() == CanBusState::bus_off);

  CanFrame restarted = off;
  restarted.id = CAN_ERR_RESTARTED;
  REQUIRE(tx.send(restarted));
  CHECK(next(rx).error_frame);
  CHECK(rx.state() == CanBusState::error_active);
  const auto c = rx.counters();
  CHECK(c.error_frames == 3);
  CHECK(c.bus_off == 1);
  CHECK(c.recoveries == 1);
  CHECK(c.rx_ok == 0);

  // The socket that did not ask for error frames sees none of them.
  REQUIRE(tx.send(frame(0x42, {9})));
  const CanFrame d = next(quiet);
  CHECK_FALSE(d.error_frame);
  CHECK(d.id == 0x42);
  CHECK(quiet.counters().error_frames == 0);
}

TEST_CASE("frames the kernel dropped for a slow reader are counted") {
  SocketCanBus tx(on("vcan0"));
  auto cfg = on("vcan0");
  cfg.receive_buffer_bytes = 1;  // the kernel raises it to its minimum: a few frames
  SocketCanBus rx(cfg);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  constexpr int kSent = 200;
  for (int i = 0; i < kSent; ++i) REQUIRE(tx.send(frame(0x300, {static_cast<std::uint8_t>(i)})));
  int received = 0;
  CanFrame f;
  while (*rx.receive(f, 0)) ++received;
  INFO("received " << received);
  CHECK(received > 0);
  CHECK(received < kSent);
  // The kernel reports its drop count with the next frame it queues after the drops.
  REQUIRE(tx.send(frame(0x301, {})));
  CHECK(next(rx).id == 0x301);
  CHECK(rx.counters().rx_overflow == static_cast<std::uint64_t>(kSent - received));
}

TEST_CASE("CAN FD frames where the interface has the FD MTU") {
  auto fd_cfg = on("vcan1");
  fd_cfg.enable_fd = true;
  SocketCanBus tx(fd_cfg);
  SocketCanBus rx(fd_cfg);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  REQUIRE(tx.fd_enabled());
  CanFrame f;
  f.id = 0x456;
  f.fd = true;
  f.len = 64;
  for (std::uint8_t i = 0; i < 64; ++i) f.data[i] = i;
  REQUIRE(tx.send(f));
  REQUIRE(tx.send(frame(0x457, {1, 2})));  // classic frames still work
  const CanFrame g = next(rx);
  CHECK(g.fd);
  CHECK(g.len == 64);
  CHECK(g.data[63] == 63);
  const CanFrame h = next(rx);
  CHECK_FALSE(h.fd);
  CHECK(h.len == 2);

  auto classic_cfg = on("vcan0");
  classic_cfg.enable_fd = true;
  SocketCanBus classic(classic_cfg);
  REQUIRE(classic.open());
  CHECK_FALSE(classic.fd_enabled());  // vcan0 has the classic MTU
  CHECK(classic.send(f).error() == Error::unsupported);
}

namespace {

// A slcan interface on a pseudo-terminal whose other end nobody reads: the tty fills,
// slcan stops its queue, and the interface's queue and then the socket fill up, as on a
// real controller that cannot get its frames onto the bus.
struct StuckSlcan {
  int master = -1;
  int slave = -1;
  std::string name;
  explicit StuckSlcan(const char* qdisc) {
    std::FILE* q = std::fopen("/proc/sys/net/core/default_qdisc", "w");
    REQUIRE(q != nullptr);
    std::fputs(qdisc, q);
    std::fclose(q);
    master = posix_openpt(O_RDWR | O_NOCTTY);
    REQUIRE(master >= 0);
    REQUIRE(grantpt(master) == 0);
    REQUIRE(unlockpt(master) == 0);
    slave = ::open(ptsname(master), O_RDWR | O_NOCTTY);
    REQUIRE(slave >= 0);
    int ldisc = 17;  // N_SLCAN
    REQUIRE(ioctl(slave, TIOCSETD, &ldisc) == 0);
    char ifname[IFNAMSIZ] = {};
    REQUIRE(ioctl(slave, SIOCGIFNAME, ifname) == 0);
    name = ifname;
    REQUIRE(guest::run({"ip", "link", "set", name, "up"}) == 0);
  }
  ~StuckSlcan() {
    ::close(slave);
    ::close(master);
  }
};

void fill_until_dropped(const char* qdisc) {
  StuckSlcan link(qdisc);
  auto cfg = on(link.name.c_str());
  cfg.send_retries = 2;
  cfg.send_retry_wait_ns = 1 * kNsPerMs;
  SocketCanBus bus(cfg);
  REQUIRE(bus.open());
  std::int64_t worst_ns = 0;
  int sent = 0;
  for (; sent < 20000; ++sent) {
    const auto t0 = guest::mono_ns();
    auto st = bus.send(frame(0x100, {1, 2, 3, 4, 5, 6, 7, 8}));
    const auto dt = guest::mono_ns() - t0;
    worst_ns = dt > worst_ns ? dt : worst_ns;
    if (!st) {
      CHECK(st.error() == Error::capacity_exceeded);
      break;
    }
  }
  INFO(link.name << " qdisc " << qdisc << ": " << sent << " frames queued before the first drop");
  CHECK(sent < 20000);
  const auto c = bus.counters();
  CHECK(c.tx_dropped == 1);
  CHECK(c.tx_retries == 2);
  CHECK(c.tx_ok == static_cast<std::uint64_t>(sent));
  // The bounded retry: 2 waits of 1 ms. The slack is for an emulated machine on a loaded
  // host; a send that blocked would not return at all.
  CHECK(worst_ns < 2 * kNsPerMs + 500 * kNsPerMs);
  // A second attempt on the still-full queue is again a bounded, counted drop.
  CHECK(bus.send(frame(0x100, {})).error() == Error::capacity_exceeded);
  CHECK(bus.counters().tx_dropped == 2);
}

}  // namespace

TEST_CASE("a full TX queue (ENOBUFS from the interface queue) is a bounded, counted drop") {
  fill_until_dropped("pfifo_fast");
}

TEST_CASE("a full TX queue (EAGAIN from the socket buffer) is a bounded, counted drop") {
  fill_until_dropped("fq_codel");  // 10240 packets: the socket's send buffer fills first
}

TEST_CASE("can-utils cansend reaches our driver") {
  SocketCanBus rx(on("vcan0"));
  REQUIRE(rx.open());
  REQUIRE(guest::run({"cansend", "vcan0", "5A1#11.22.33"}) == 0);
  const CanFrame f = next(rx);
  CHECK(f.id == 0x5A1);
  REQUIRE(f.len == 3);
  CHECK(f.data[2] == 0x33);
  REQUIRE(guest::run({"cansend", "vcan0", "20000040#0000000000000000"}) == 0);  // bus-off
  CHECK(next(rx).error_frame);
  CHECK(rx.state() == CanBusState::bus_off);
}

TEST_CASE("can-utils candump reads what our driver sends") {
  SocketCanBus tx(on("vcan0"));
  REQUIRE(tx.open());
  const std::string log = "/tmp/candump-peer.log";
  const pid_t pid = guest::spawn({"candump", "-L", "vcan0,321:7FF"}, log);
  REQUIRE(pid > 0);
  // candump is ready once it has logged one of our sync frames.
  REQUIRE(guest::until([&] { return !guest::read_file(log).empty(); },
                       [&] { (void)tx.send(frame(0x321, {0})); guest::brief_wait(); }));
  REQUIRE(tx.send(frame(0x321, {0xDE, 0xAD, 0xBE, 0xEF})));
  REQUIRE(guest::until([&] { return guest::read_file(log).find("321#DEADBEEF") != std::string::npos; },
                       guest::brief_wait));
  guest::stop(pid);
  const std::string text = guest::read_file(log);
  const auto pos = text.find("321#DEADBEEF");
  const auto start = text.rfind('\n', pos);
  const std::string line = text.substr(start == std::string::npos ? 0 : start + 1,
                                       text.find('\n', pos) - (start == std::string::npos ? 0 : start + 1));
  auto rec = footing::platform::parse_candump_line(line);
  REQUIRE(rec.has_value());
  CHECK(rec->iface == "vcan0");
  CHECK(rec->frame.id == 0x321);
  CHECK(rec->frame.len == 4);
}

TEST_CASE("footing-candump logs frames in the format canplayer replays") {
  SocketCanBus tx(on("vcan0"));
  REQUIRE(tx.open());
  const std::string log = "/tmp/footing-candump.log";
  const std::string err = "/tmp/footing-candump.err";
  const pid_t pid = guest::spawn({"footing-candump", "vcan0", "--log", log, "--filter", "654:7FF",
                                  "--filter", "1F000000:1F000000"},
                                 {}, err);
  REQUIRE(pid > 0);
  REQUIRE(guest::until([&] { return !guest::read_file(log).empty(); },
                       [&] { (void)tx.send(frame(0x654, {0})); guest::brief_wait(); }));
  REQUIRE(tx.send(frame(0x654, {0xCA, 0xFE})));
  REQUIRE(tx.send(frame(0x1F123456, {1, 2, 3, 4, 5, 6, 7, 8}, true)));
  REQUIRE(tx.send(frame(0x655, {0xBA, 0xD0})));  // filtered out
  REQUIRE(guest::until([&] { return guest::read_file(log).find("1F123456#") != std::string::npos; },
                       guest::brief_wait));
  // A controller going bus-off and restarting (from can-utils' cansend) is logged as two
  // error frames and reported on standard error as state changes.
  REQUIRE(guest::run({"cansend", "vcan0", "20000040#0000000000000000"}) == 0);
  REQUIRE(guest::run({"cansend", "vcan0", "20000100#0000000000000000"}) == 0);
  REQUIRE(guest::until([&] { return guest::read_file(log).find("20000100#") != std::string::npos; },
                       guest::brief_wait));
  CHECK(guest::stop(pid) == 0);
  const std::string diag = guest::read_file(err);
  INFO(diag);
  CHECK(diag.find("vcan0 bus state error-active -> bus-off") != std::string::npos);
  CHECK(diag.find("vcan0 bus state bus-off -> error-active") != std::string::npos);
  CHECK(diag.find("1 bus-off, 1 recoveries") != std::string::npos);
  const std::string text = guest::read_file(log);
  CHECK(text.find("vcan0 654#CAFE\n") != std::string::npos);
  CHECK(text.find("vcan0 1F123456#0102030405060708\n") != std::string::npos);
  CHECK(text.find("655#") == std::string::npos);
  // Every line parses, and can-utils' canplayer replays the file onto the bus.
  std::size_t lines = 0;
  for (std::size_t p = 0; p < text.size();) {
    const auto nl = text.find('\n', p);
    REQUIRE(nl != std::string::npos);
    CHECK(footing::platform::parse_candump_line(text.substr(p, nl - p)).has_value());
    ++lines;
    p = nl + 1;
  }
  SocketCanBus rx(on("vcan0"));
  REQUIRE(rx.open());
  REQUIRE(guest::run({"canplayer", "-t", "-I", log}) == 0);
  std::size_t replayed = 0;
  CanFrame f;
  bool saw_cafe = false;
  while (*rx.receive(f, 200 * kNsPerMs)) {
    ++replayed;
    saw_cafe |= f.id == 0x654 && f.len == 2 && f.data[0] == 0xCA;
  }
  CHECK(replayed == lines);  // error frames included: our receiver subscribes to them
  CHECK(saw_cafe);
}

TEST_CASE("an interface that is removed and comes back is re-opened") {
  REQUIRE(guest::run({"ip", "link", "add", "dev", "vcan2", "type", "vcan"}) == 0);
  REQUIRE(guest::run({"ip", "link", "set", "vcan2", "up"}) == 0);
  auto cfg = on("vcan2");
  cfg.filters = {{0x10, 0x7F0, false, false}};  // the kernel drops filters on removal
  cfg.rebind_backoff_min_ns = 10 * kNsPerMs;
  cfg.rebind_backoff_max_ns = 50 * kNsPerMs;
  SocketCanBus bus(cfg);
  SocketCanBus peer(on("vcan2"));
  REQUIRE(bus.open());
  REQUIRE(guest::run({"ip", "link", "del", "vcan2"}) == 0);
  CanFrame f;
  auto r = bus.receive(f, 100 * kNsPerMs);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::not_connected);
  CHECK(bus.vanished() == 1);
  CHECK(bus.send(frame(0x10, {1})).error() == Error::not_connected);
  r = bus.receive(f, 100 * kNsPerMs);  // still gone: a re-open attempt fails
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::not_connected);
  CHECK(bus.rebinds() == 0);

  REQUIRE(guest::run({"ip", "link", "add", "dev", "vcan2", "type", "vcan"}) == 0);
  REQUIRE(guest::run({"ip", "link", "set", "vcan2", "up"}) == 0);
  REQUIRE(guest::until([&] { return bus.rebinds() == 1; }, [&] { (void)bus.receive(f, 20 * kNsPerMs); }));
  REQUIRE(peer.open());
  REQUIRE(peer.send(frame(0x21, {1})));  // blocked by the filter, which must be back
  REQUIRE(peer.send(frame(0x11, {2})));
  CHECK(next(bus).id == 0x11);
  CHECK(bus.send(frame(0x12, {3})).has_value());
  CHECK(bus.io_errors() == 0);
  REQUIRE(guest::run({"ip", "link", "del", "vcan2"}) == 0);
}

TEST_CASE("an interface that goes down reports not_connected, and works again when up") {
  SocketCanBus bus(on("vcan0"));
  SocketCanBus peer(on("vcan0"));
  REQUIRE(bus.open());
  REQUIRE(peer.open());
  REQUIRE(guest::run({"ip", "link", "set", "vcan0", "down"}) == 0);
  CanFrame f;
  auto r = bus.receive(f, 0);
  REQUIRE_FALSE(r.has_value());
  CHECK(r.error() == Error::not_connected);
  CHECK(peer.send(frame(0x20, {1})).error() == Error::not_connected);
  REQUIRE(guest::run({"ip", "link", "set", "vcan0", "up"}) == 0);
  REQUIRE(peer.send(frame(0x21, {2})));
  CHECK(next(bus).id == 0x21);
  CHECK(bus.vanished() == 0);  // down is not gone: the binding survives
}
