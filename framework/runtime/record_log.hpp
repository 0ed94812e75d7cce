#pragma once
// The binary record of port traffic at component boundaries, for replay and for comparing
// runs. Layout (host byte order, little-endian on the targets hitch runs on):
//   "HITCHREC" u32 schema_version u32 port_count
//   per port:   u16 component u16 port u8 is_output u8 connected u32 sample_bytes u16 n name[n] u16 m type[m]
//   u32 metadata_bytes metadata[metadata_bytes]   (what the recording process says rebuilds the graph)
//   u32 header_crc                                 (CRC-32 of everything after the magic up to here)
//   per record: u8 kind u32 id u64 tick i64 stamp_ns u64 step u32 size bytes[size] u32 crc
//               (crc: CRC-32 of the record's fields before it)
// The checksums let a reader tell a corrupt log from a run that behaved differently: a flipped
// bit in an input would otherwise replay as a mismatch, or as nothing where the value is unused.
// id is the port's index in the port table, or the component's index for step, discarded and
// event.
// The cyclic thread pushes records into a lock-free queue; a writer thread appends them.
#include <array>
#include <atomic>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "framework/runtime/spsc_queue.hpp"

namespace hitch::rt {

inline constexpr std::uint32_t kRecordSchemaVersion = 3;
inline constexpr std::uint32_t kMaxRecordMetadataBytes = 16u << 20;
// The largest port sample that can be recorded: the DDS SupervisorStatus sample (about 2.1 KB)
// is the largest a deployment records.
inline constexpr std::size_t kMaxRecordBytes = 4096;

enum class RecordKind : std::uint8_t {
  step = 0,       // a release of component id: tick, stamp (release time), step number, StepTiming
  input = 1,      // a latched input sample of that step; stamp is the sample's own stamp
  output = 2,     // an output the step wrote, published at the deadline; stamp is the release time
  fallback = 3,   // an output the runtime published from the fallback instead
  discarded = 4,  // the step's result was not used (overrun, timed out or error)
  event = 5,      // a runtime event given to an event subscriber with step `step` (an rt::Event)
};

// The payload of a step record: what replay needs to rebuild the StepContext.
struct StepTiming {
  std::int64_t period_ns;
  std::int64_t deadline_ns;
};

struct RecordPortInfo {
  std::uint16_t component = 0;
  std::uint16_t port = 0;  // index within the component's inputs or outputs
  bool is_output = false;
  bool connected = true;  // an input wired to an output in the recorded graph
  std::uint32_t sample_bytes = 0;
  std::string name;  // "component.port"
  std::string type;
};

struct RecordSlot {
  RecordKind kind = RecordKind::step;
  std::uint32_t id = 0;
  std::uint64_t tick = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t step = 0;
  std::uint32_t size = 0;
  std::array<unsigned char, kMaxRecordBytes> bytes{};
};

class RecordWriter {
 public:
  // lossless: push waits for room (lockstep); otherwise a full queue drops and counts.
  RecordWriter(const std::string& path, std::vector<RecordPortInfo> ports, std::size_t capacity, bool lossless,
               const std::string& metadata = "");
  ~RecordWriter();  // writes what is queued, then closes
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  bool ok() const noexcept { return ok_; }
  void push(const RecordSlot& slot) noexcept;
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  const std::vector<RecordPortInfo>& ports() const noexcept { return ports_; }

 private:
  void drain();
  std::vector<RecordPortInfo> ports_;
  std::ofstream out_;
  std::uint32_t header_crc_ = 0;
  bool ok_ = false;
  bool lossless_;
  SpscQueue<RecordSlot> queue_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct Record {
  RecordKind kind;
  std::uint32_t id;
  std::uint64_t tick;
  std::int64_t stamp_ns;
  std::uint64_t step;
  std::vector<unsigned char> bytes;
};

struct RecordedLog {
  std::uint32_t schema_version = 0;
  std::vector<RecordPortInfo> ports;
  std::string metadata;
  std::vector<Record> records;
};

// Reads a whole log; on failure returns nullopt and says why in error (bad magic, a schema
// version this build cannot read, a truncated record, a checksum that does not match, an id
// outside the port table).
std::optional<RecordedLog> read_record_log(const std::string& path, std::string& error);

}  // namespace hitch::rt
