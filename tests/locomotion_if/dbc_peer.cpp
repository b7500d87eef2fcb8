// C++ side of the DBC cross-check (dbc_crosscheck.py). It knows the contract only through
// the locomotion_if codec; the Python side knows it only through footing.dbc and canmatrix.
//
//   loco_dbc_peer info     message table and every signal with its limits, in DBC units
//   loco_dbc_peer encode   frames encoded by our codec, each signal at min, mid and max
//   loco_dbc_peer scenario a candump log of a short walk (for the footing-gaitsel test):
//                          concrete, a planned change to sand, flicker, a corrupted and a
//                          repeated frame, 0.6 s of silence, sand again
//   loco_dbc_peer scenario-shape  the same for the shape messages: a kerb, then a gap
//   loco_dbc_peer decode   reads "<id-hex> <data-hex>" lines on stdin, prints what our
//                          codec decodes ("<status> name=value ...")
//
// Values are printed in the DBC's physical units as exact decimals (mm -> m with three
// decimals), so the Python side compares Decimals, not floats.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "footing/locomotion_if/codec.hpp"
#include "footing/locomotion_if/contract.hpp"
#include "footing/locomotion_if/transmitter.hpp"

using namespace footing::loco;

namespace {

// One signal of one message: value in the struct's unit, `milli` when the DBC unit is
// 1000 times larger (mm in the struct, m in the DBC).
template <typename Msg>
struct Sig {
  std::string name;
  long min, max, step;
  bool milli;
  std::function<long(const Msg&)> get;
  std::function<void(Msg&, long)> set;
};

std::string phys(long v, bool milli) {
  if (!milli) return std::to_string(v);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld.%03ld", v / 1000, v % 1000);
  return buf;
}

template <typename E>
long num(E e) {
  return static_cast<long>(e);
}

std::vector<Sig<TerrainZones>> zone_sigs() {
  std::vector<Sig<TerrainZones>> v;
  const char* bands[] = {"near", "mid", "far"};
  const char* sides[] = {"left", "right"};
  for (int b = 0; b < kBandCount; ++b) {
    for (int s = 0; s < kSideCount; ++s) {
      const std::string p = std::string(bands[b]) + "_" + sides[s];
      const auto bi = static_cast<std::size_t>(b), si = static_cast<std::size_t>(s);
      v.push_back({p + "_class", 0, 4, 1, false,
                   [bi, si](const TerrainZones& m) { return num(m.zone[bi][si].terrain_class); },
                   [bi, si](TerrainZones& m, long x) {
                     m.zone[bi][si].terrain_class = static_cast<TerrainClass>(x);
                   }});
      v.push_back(
          {p + "_confidence_pct", 0, 100, 5, false,
           [bi, si](const TerrainZones& m) { return static_cast<long>(m.zone[bi][si].confidence_pct); },
           [bi, si](TerrainZones& m, long x) {
             m.zone[bi][si].confidence_pct = static_cast<std::uint8_t>(x);
           }});
    }
  }
  return v;
}

std::vector<Sig<TerrainChange>> change_sigs() {
  return {
      {"change_distance_m", 0, kNoChange_mm, 1, true,
       [](const TerrainChange& m) { return static_cast<long>(m.distance_mm); },
       [](TerrainChange& m, long x) { m.distance_mm = static_cast<std::uint16_t>(x); }},
      {"change_distance_sigma_m", 0, kMaxChangeSigma_mm, kChangeSigmaStep_mm, true,
       [](const TerrainChange& m) { return static_cast<long>(m.distance_sigma_mm); },
       [](TerrainChange& m, long x) { m.distance_sigma_mm = static_cast<std::uint16_t>(x); }},
      {"current_class", 0, 4, 1, false, [](const TerrainChange& m) { return num(m.current_class); },
       [](TerrainChange& m, long x) { m.current_class = static_cast<TerrainClass>(x); }},
      {"current_confidence_pct", 0, 100, 5, false,
       [](const TerrainChange& m) { return static_cast<long>(m.current_confidence_pct); },
       [](TerrainChange& m, long x) { m.current_confidence_pct = static_cast<std::uint8_t>(x); }},
      {"next_class", 0, 4, 1, false, [](const TerrainChange& m) { return num(m.next_class); },
       [](TerrainChange& m, long x) { m.next_class = static_cast<TerrainClass>(x); }},
      {"next_confidence_pct", 0, 100, 5, false,
       [](const TerrainChange& m) { return static_cast<long>(m.next_confidence_pct); },
       [](TerrainChange& m, long x) { m.next_confidence_pct = static_cast<std::uint8_t>(x); }},
  };
}

std::vector<Sig<PerceptionStatus>> status_sigs() {
  auto health = [](const char* name, Health PerceptionStatus::*f) {
    return Sig<PerceptionStatus>{name,
                                 0,
                                 3,
                                 1,
                                 false,
                                 [f](const PerceptionStatus& m) { return num(m.*f); },
                                 [f](PerceptionStatus& m, long x) { m.*f = static_cast<Health>(x); }};
  };
  return {
      {"perception_state", 0, 3, 1, false, [](const PerceptionStatus& m) { return num(m.state); },
       [](PerceptionStatus& m, long x) { m.state = static_cast<PerceptionState>(x); }},
      health("laser_health", &PerceptionStatus::laser),
      health("tilt_health", &PerceptionStatus::tilt),
      health("camera_health", &PerceptionStatus::camera),
      health("can_health", &PerceptionStatus::can),
      {"processing_latency_ms", 0, kMaxLatency_ms, 1, false,
       [](const PerceptionStatus& m) { return static_cast<long>(m.processing_latency_ms); },
       [](PerceptionStatus& m, long x) { m.processing_latency_ms = static_cast<std::uint16_t>(x); }},
      {"dropped_laser_scans_total", 0, kDroppedTotalModulo - 1, 1, false,
       [](const PerceptionStatus& m) { return static_cast<long>(m.dropped_laser_scans_total); },
       [](PerceptionStatus& m, long x) { m.dropped_laser_scans_total = static_cast<std::uint16_t>(x); }},
      {"dropped_camera_frames_total", 0, kDroppedTotalModulo - 1, 1, false,
       [](const PerceptionStatus& m) { return static_cast<long>(m.dropped_camera_frames_total); },
       [](PerceptionStatus& m, long x) { m.dropped_camera_frames_total = static_cast<std::uint16_t>(x); }},
  };
}

// Unknown steps and slopes are struct sentinels; on the wire (and in the DBC) they are the
// top raw value, so the signal is printed as that value (0.635 m, 63 deg).
long step_wire(std::uint16_t mm) {
  return mm == kStepUnknown_mm ? 635 : static_cast<long>(mm);
}
std::uint16_t step_struct(long x) {
  return x == 635 ? kStepUnknown_mm : static_cast<std::uint16_t>(x);
}
long slope_wire(std::uint8_t deg) {
  return deg == kSlopeUnknown_deg ? 63 : static_cast<long>(deg);
}
std::uint8_t slope_struct(long x) {
  return x == 63 ? kSlopeUnknown_deg : static_cast<std::uint8_t>(x);
}

std::vector<Sig<TerrainShape>> shape_sigs(Band band) {
  const char* bands[] = {"near", "mid", "far"};
  const char* sides[] = {"left", "right"};
  std::vector<Sig<TerrainShape>> v;
  for (std::size_t s = 0; s < kSideCount; ++s) {
    const std::string p = std::string(bands[static_cast<int>(band)]) + "_" + sides[s];
    v.push_back({p + "_negotiability", 0, 4, 1, false,
                 [s](const TerrainShape& m) { return num(m.zone[s].negotiability); },
                 [s](TerrainShape& m, long x) { m.zone[s].negotiability = static_cast<Negotiability>(x); }});
    v.push_back({p + "_step_up_m", 0, 635, 5, true,
                 [s](const TerrainShape& m) { return step_wire(m.zone[s].step_up_mm); },
                 [s](TerrainShape& m, long x) { m.zone[s].step_up_mm = step_struct(x); }});
    v.push_back({p + "_step_down_m", 0, 635, 5, true,
                 [s](const TerrainShape& m) { return step_wire(m.zone[s].step_down_mm); },
                 [s](TerrainShape& m, long x) { m.zone[s].step_down_mm = step_struct(x); }});
    v.push_back({p + "_slope_deg", 0, 63, 1, false,
                 [s](const TerrainShape& m) { return slope_wire(m.zone[s].slope_deg); },
                 [s](TerrainShape& m, long x) { m.zone[s].slope_deg = slope_struct(x); }});
  }
  return v;
}

std::vector<Sig<TerrainHazard>> hazard_sigs() {
  return {
      {"hazard_kind", 0, 3, 1, false, [](const TerrainHazard& m) { return num(m.kind); },
       [](TerrainHazard& m, long x) { m.kind = static_cast<HazardKind>(x); }},
      {"hazard_distance_m", 0, kHazardNoDistance_mm, kHazardDistanceStep_mm, true,
       [](const TerrainHazard& m) { return static_cast<long>(m.distance_mm); },
       [](TerrainHazard& m, long x) { m.distance_mm = static_cast<std::uint16_t>(x); }},
      {"hazard_search_range_m", 0, kMaxSearchRange_mm, kHazardDistanceStep_mm, true,
       [](const TerrainHazard& m) { return static_cast<long>(m.search_range_mm); },
       [](TerrainHazard& m, long x) { m.search_range_mm = static_cast<std::uint16_t>(x); }},
      {"hazard_height_m", 0, 635, 5, true, [](const TerrainHazard& m) { return step_wire(m.height_mm); },
       [](TerrainHazard& m, long x) { m.height_mm = step_struct(x); }},
  };
}

TerrainShape shape_proto(Band b) {
  TerrainShape m;
  m.band = b;
  return m;
}

std::string hex(const std::uint8_t* d, std::size_t n) {
  std::string s;
  char b[3];
  for (std::size_t i = 0; i < n; ++i) {
    std::snprintf(b, sizeof b, "%02X", d[i]);
    s += b;
  }
  return s;
}

template <typename Msg>
void print_values(const Msg& m, const std::vector<Sig<Msg>>& sigs) {
  for (const auto& s : sigs) std::cout << ' ' << s.name << '=' << phys(s.get(m), s.milli);
}

template <typename Msg>
void info_of(MessageKind k, const std::vector<Sig<Msg>>& sigs) {
  const MessageInfo& i = info(k);
  std::cout << "message " << i.name << ' ' << (kDefaultBaseId + i.id_offset) << ' ' << i.data_id << ' '
            << i.cycle_ms << ' ' << i.timeout_ms << '\n';
  for (const auto& s : sigs) {
    std::cout << "signal " << i.name << ' ' << s.name << ' ' << phys(s.min, s.milli) << ' '
              << phys(s.max, s.milli) << '\n';
  }
}

// Baseline message: every signal at a distinct valid value, then one signal at a time at
// min, mid and max. The counter walks 0..15 and wraps.
template <typename Msg>
void encode_all(MessageKind k, const std::vector<Sig<Msg>>& sigs, int& counter, const Msg& proto = Msg{}) {
  const MessageInfo& i = info(k);
  Msg base = proto;
  for (std::size_t n = 0; n < sigs.size(); ++n) {
    const auto& s = sigs[n];
    const long span = (s.max - s.min) / s.step;
    s.set(base, s.min + static_cast<long>((n * 7 + 1) % static_cast<std::size_t>(span + 1)) * s.step);
  }
  for (const auto& s : sigs) {
    const long mid = s.min + ((s.max - s.min) / 2 / s.step) * s.step;
    for (const long v : {s.min, mid, s.max}) {
      Msg m = base;
      s.set(m, v);
      std::uint8_t f[kFrameLen];
      const auto c = static_cast<std::uint8_t>(counter);
      counter = (counter + 1) % 16;
      if (!encode(m, c, f)) {
        std::cerr << "encode refused " << s.name << '=' << v << '\n';
        std::exit(1);
      }
      std::cout << "frame " << i.name << ' ' << (kDefaultBaseId + i.id_offset) << ' ' << hex(f, kFrameLen)
                << " counter=" << static_cast<int>(c);
      print_values(m, sigs);
      std::cout << '\n';
    }
  }
}

template <typename Msg>
void decode_one(const std::uint8_t* d, std::size_t n, const std::vector<Sig<Msg>>& sigs, Msg m = Msg{}) {
  DecodeStatus st = DecodeStatus::ok;
  if constexpr (std::is_same_v<Msg, TerrainShape>) {
    st = decode(d, n, m.band, m);
  } else {
    st = decode(d, n, m);
  }
  std::cout << to_string(st);
  if (st == DecodeStatus::ok) {
    std::cout << " counter=" << static_cast<int>(alive_counter(d));
    print_values(m, sigs);
  }
  std::cout << '\n';
}

void candump(long t_ms, const TxFrame& f) {
  std::printf("(%ld.%06ld) vcan0 %03X#%s\n", t_ms / 1000, (t_ms % 1000) * 1000, f.id,
              hex(f.data, f.len).c_str());
}

TerrainZones zones_of(TerrainClass c, std::uint8_t conf) {
  TerrainZones z;
  for (auto& band : z.zone) band[0] = band[1] = {c, conf};
  return z;
}

void scenario() {
  TerrainTransmitter tx;
  PerceptionStatus st;
  st.state = PerceptionState::ok;
  st.laser = st.tilt = st.camera = st.can = Health::ok;
  st.processing_latency_ms = 140;
  TxFrame f;
  for (long t = 1000; t <= 7000; t += 100) {
    if (t > 4600 && t < 5200) continue;  // sender silent
    TerrainClass here = t < 3000 ? TerrainClass::concrete : TerrainClass::sand;
    if (t >= 4000 && t < 4500 && (t / 100) % 2 == 1) here = TerrainClass::grass;  // flicker
    TerrainChange ch;
    ch.current_class = here;
    ch.current_confidence_pct = 90;
    if (t >= 2000 && t < 3000) {  // sand announced, walking at 0.6 m/s
      ch.distance_mm = static_cast<std::uint16_t>((3000 - t) * 6 / 10);
      ch.distance_sigma_mm = 20;
      ch.next_class = TerrainClass::sand;
      ch.next_confidence_pct = 85;
    }
    tx.make(st, f);
    candump(t, f);
    tx.make(zones_of(here, 90), f);
    if (t == 4550 - 50) {
      TxFrame bad = f;
      bad.data[4] ^= 0x08;
      candump(t + 1, bad);  // corrupted copy
      candump(t + 2, f);    // the good frame
      candump(t + 3, f);    // and a repeat
    } else {
      candump(t + 1, f);
    }
    tx.make(ch, f);
    candump(t + 4, f);
  }
}

// footing-terrain-2: concrete, flat and free; a 0.12 m kerb in the mid then the near band
// (2.5..3.0 s), flat again, a gap in the mid band from 7.0 s.
void scenario_shape() {
  TerrainTransmitter tx;
  PerceptionStatus st;
  st.state = PerceptionState::ok;
  st.laser = st.tilt = st.camera = st.can = Health::ok;
  st.processing_latency_ms = 140;
  TxFrame f;
  for (long t = 1000; t <= 7500; t += 100) {
    tx.make(st, f);
    candump(t, f);
    tx.make(zones_of(TerrainClass::concrete, 90), f);
    candump(t + 1, f);
    for (const Band b : {Band::near, Band::mid, Band::far}) {
      TerrainShape m;
      m.band = b;
      for (ZoneShape& z : m.zone) z = {Negotiability::free, 10, 10, 2};
      if (t >= 2500 && t < 2800 && b == Band::mid) m.zone[0].step_up_mm = 120;
      if (t >= 2800 && t < 3000 && b == Band::near) m.zone[0].step_up_mm = 120;
      if (t >= 7000 && b == Band::mid) m.zone[1].negotiability = Negotiability::gap;
      tx.make(m, f);
      candump(t + 2 + static_cast<long>(b), f);
    }
    TerrainHazard h;
    h.kind = t >= 6500 ? HazardKind::gap : HazardKind::none;
    h.distance_mm = t >= 6500 ? static_cast<std::uint16_t>(1000 - (t - 6500) / 2) : kHazardNoDistance_mm;
    h.search_range_mm = 3000;
    h.height_mm = t >= 6500 ? kStepUnknown_mm : 0;
    tx.make(h, f);
    candump(t + 5, f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "info") {
    info_of(MessageKind::terrain_zones, zone_sigs());
    info_of(MessageKind::terrain_change, change_sigs());
    info_of(MessageKind::perception_status, status_sigs());
    for (const Band b : {Band::near, Band::mid, Band::far}) info_of(shape_kind(b), shape_sigs(b));
    info_of(MessageKind::terrain_hazard, hazard_sigs());
    return 0;
  }
  if (cmd == "encode") {
    int counter = 0;
    encode_all(MessageKind::terrain_zones, zone_sigs(), counter);
    encode_all(MessageKind::terrain_change, change_sigs(), counter);
    encode_all(MessageKind::perception_status, status_sigs(), counter);
    for (const Band b : {Band::near, Band::mid, Band::far})
      encode_all(shape_kind(b), shape_sigs(b), counter, shape_proto(b));
    encode_all(MessageKind::terrain_hazard, hazard_sigs(), counter);
    return 0;
  }
  if (cmd == "scenario") {
    scenario();
    return 0;
  }
  if (cmd == "scenario-shape") {
    scenario_shape();
    return 0;
  }
  if (cmd == "decode") {
    std::string line;
    while (std::getline(std::cin, line)) {
      std::istringstream in(line);
      unsigned long id = 0;
      std::string data;
      in >> std::hex >> id >> data;
      std::vector<std::uint8_t> bytes;
      for (std::size_t i = 0; i + 1 < data.size(); i += 2) {
        bytes.push_back(static_cast<std::uint8_t>(std::stoul(data.substr(i, 2), nullptr, 16)));
      }
      const long off = static_cast<long>(id) - kDefaultBaseId;
      if (off == 0) {
        decode_one(bytes.data(), bytes.size(), zone_sigs());
      } else if (off == 1) {
        decode_one(bytes.data(), bytes.size(), change_sigs());
      } else if (off == 2) {
        decode_one(bytes.data(), bytes.size(), status_sigs());
      } else if (off >= 3 && off <= 5) {
        const auto b = static_cast<Band>(off - 3);
        decode_one(bytes.data(), bytes.size(), shape_sigs(b), shape_proto(b));
      } else if (off == 6) {
        decode_one(bytes.data(), bytes.size(), hazard_sigs());
      } else {
        std::cout << "unknown_id\n";
      }
    }
    return 0;
  }
  std::cerr << "usage: loco_dbc_peer info|encode|decode|scenario|scenario-shape\n";
  return 2;
}
