#include <catch2/catch.hpp>

#include "footing/hal/sim_can/sim_can_bus.hpp"

using namespace footing;
using namespace footing::hal;

namespace {
CanFrame frame(std::uint32_t id, std::uint8_t b0) {
  CanFrame f;
  f.id = id;
  f.len = 1;
  f.data[0] = b0;
  return f;
}
}  // namespace

TEST_CASE("frames sent by one node reach the others, stamped, in order") {
  SimClock clock(5'000);
  SimCanWire wire(clock);
  SimCanBus a(wire, 4), b(wire, 4), c(wire, 4);
  REQUIRE(a.open());
  REQUIRE(b.open());
  REQUIRE(c.open());
  REQUIRE(a.send(frame(0x100, 1)));
  clock.advance_ns(10);
  REQUIRE(a.send(frame(0x101, 2)));
  CanFrame got;
  REQUIRE(b.receive(got, 0).value());
  CHECK(got.id == 0x100);
  CHECK(got.stamp_ns == 5'000);
  REQUIRE(b.receive(got, 0).value());
  CHECK(got.id == 0x101);
  CHECK(got.stamp_ns == 5'010);
  CHECK_FALSE(b.receive(got, 0).value());
  CHECK_FALSE(a.receive(got, 0).value());  // a node does not hear itself
  REQUIRE(c.receive(got, 0).value());
  CHECK(a.counters().tx_ok == 2);
}

TEST_CASE("a full receive queue counts its overflow") {
  SimClock clock;
  SimCanWire wire(clock);
  SimCanBus tx(wire, 1), rx(wire, 2);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  for (std::uint8_t i = 0; i < 5; ++i) REQUIRE(tx.send(frame(0x10, i)));
  CHECK(rx.counters().rx_overflow == 3);
  CanFrame got;
  REQUIRE(rx.receive(got, 0).value());
  CHECK(got.data[0] == 0);
}

TEST_CASE("bus-off fails sends until it passes, then recovery is counted") {
  SimClock clock;
  SimCanWire wire(clock);
  SimCanBus tx(wire, 2), rx(wire, 2);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  wire.inject_bus_off(100);
  CHECK(tx.state() == CanBusState::bus_off);
  auto r = tx.send(frame(0x1, 0));
  REQUIRE_FALSE(r);
  CHECK(r.error() == Error::not_connected);
  clock.advance_ns(100);
  CHECK(tx.state() == CanBusState::error_active);
  REQUIRE(tx.send(frame(0x1, 0)));
  const auto n = tx.counters();
  CHECK(n.bus_off == 1);
  CHECK(n.recoveries == 1);
  CHECK(n.tx_dropped == 1);
}

TEST_CASE("a full TX queue is retried a bounded number of times, then dropped") {
  SimClock clock;
  SimCanWire wire(clock);
  SimCanBus tx(wire, 2, 2), rx(wire, 2);
  REQUIRE(tx.open());
  REQUIRE(rx.open());
  wire.inject_tx_full(2);  // two retries absorb it
  REQUIRE(tx.send(frame(0x1, 0)));
  CHECK(tx.counters().tx_retries == 2);
  wire.inject_tx_full(10);
  auto r = tx.send(frame(0x1, 0));
  REQUIRE_FALSE(r);
  CHECK(r.error() == Error::timeout);
  CHECK(tx.counters().tx_dropped == 1);
}
