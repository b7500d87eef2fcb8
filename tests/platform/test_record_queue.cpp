// The recorder thread: records from two producer threads reach the disk in order per
// stream, refusals are counted, submit() allocates nothing, stop() drains.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <thread>

#include "alloc_counter.hpp"
#include "footing/platform/record_queue.hpp"

namespace fs = std::filesystem;
using namespace footing;
using namespace footing::platform;

TEST_CASE("two producers record through the recorder thread, in order per stream", "[record][recorder]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("footing-recorder-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  constexpr std::int64_t kPerProducer = 3000;
  std::uint64_t dropped_laser = 0, dropped_camera = 0;
  {
    auto w = RecordWriter::open({dir, 64 << 20, 1 << 20});
    REQUIRE(w.has_value());
    Recorder rec(std::move(*w));
    RecordChannel& laser = rec.add_channel(64, 256);
    RecordChannel& camera = rec.add_channel(8, 4096);
    rec.start();
    auto producer = [](RecordChannel& ch, StreamId id, std::size_t size, std::uint64_t& allocations) {
      std::vector<std::byte> buf(size);
      footing::test::AllocationCounter counter;
      for (std::int64_t i = 0; i < kPerProducer; ++i) {
        std::memcpy(buf.data(), &i, sizeof i);
        (void)ch.submit(id, i, buf);
      }
      allocations = counter.allocations();
    };
    std::uint64_t alloc_laser = 1, alloc_camera = 1;
    std::thread a(producer, std::ref(laser), StreamId::scip_bytes, 200, std::ref(alloc_laser));
    std::thread b(producer, std::ref(camera), StreamId::camera_frame, 4000, std::ref(alloc_camera));
    a.join();
    b.join();
    CHECK(alloc_laser == 0);
    CHECK(alloc_camera == 0);
    std::vector<std::byte> too_big(257);
    CHECK_FALSE(laser.submit(StreamId::scip_bytes, 0, too_big));
    rec.stop();
    dropped_laser = laser.dropped() - 1;  // the too-big one
    dropped_camera = camera.dropped();
    CHECK(rec.written() + laser.dropped() + camera.dropped() == 2 * kPerProducer + 1);
    CHECK(rec.write_errors() == 0);
  }
  auto r = RecordReader::open(dir);
  REQUIRE(r.has_value());
  std::map<StreamId, std::int64_t> last{{StreamId::scip_bytes, -1}, {StreamId::camera_frame, -1}};
  std::map<StreamId, std::uint64_t> count;
  Record rec;
  bool ordered = true;
  while (*(*r)->next(rec)) {
    std::int64_t i = 0;
    std::memcpy(&i, rec.payload.data(), sizeof i);
    ordered = ordered && i == rec.stamp_ns && i > last[rec.stream];
    last[rec.stream] = i;
    ++count[rec.stream];
  }
  CHECK(ordered);
  CHECK(count[StreamId::scip_bytes] + dropped_laser == kPerProducer);
  CHECK(count[StreamId::camera_frame] + dropped_camera == kPerProducer);
  CHECK((*r)->counters().corrupt == 0);
  fs::remove_all(dir);
}
