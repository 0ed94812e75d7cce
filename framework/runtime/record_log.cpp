#include "framework/runtime/record_log.hpp"

#include <chrono>
#include <cstring>

#include "framework/checksum/crc32.hpp"
#include "framework/runtime/event.hpp"

namespace hitch::rt {
namespace {

constexpr char kMagic[8] = {'H', 'I', 'T', 'C', 'H', 'R', 'E', 'C'};

// Writes `value` and adds its bytes to `crc`.
template <typename T>
void put(std::ofstream& out, std::uint32_t& crc, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
  crc = checksum::crc32_update(crc, &value, sizeof(T));
}
void put_bytes(std::ofstream& out, std::uint32_t& crc, const void* data, std::size_t size) {
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  crc = checksum::crc32_update(crc, data, size);
}
void put_string(std::ofstream& out, std::uint32_t& crc, const std::string& text) {
  put(out, crc, static_cast<std::uint16_t>(text.size()));
  put_bytes(out, crc, text.data(), text.size());
}
// Reads `value` and adds its bytes to `crc`.
template <typename T>
bool get(std::ifstream& in, std::uint32_t& crc, T& value) {
  if (!in.read(reinterpret_cast<char*>(&value), sizeof(T))) return false;
  crc = checksum::crc32_update(crc, &value, sizeof(T));
  return true;
}
bool get_bytes(std::ifstream& in, std::uint32_t& crc, void* data, std::size_t size) {
  if (!in.read(static_cast<char*>(data), static_cast<std::streamsize>(size))) return false;
  crc = checksum::crc32_update(crc, data, size);
  return true;
}
bool get_string(std::ifstream& in, std::uint32_t& crc, std::string& text) {
  std::uint16_t size = 0;
  if (!get(in, crc, size)) return false;
  text.resize(size);
  return get_bytes(in, crc, text.data(), size);
}
// Writes the checksum of what precedes it (itself outside any checksum).
void put_checksum(std::ofstream& out, std::uint32_t crc) {
  out.write(reinterpret_cast<const char*>(&crc), sizeof(crc));
}
// The stored checksum that follows what `crc` covers.
bool get_checksum(std::ifstream& in, std::uint32_t& stored) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&stored), sizeof(stored)));
}

}  // namespace

RecordWriter::RecordWriter(const std::string& path, std::vector<RecordPortInfo> ports, std::size_t capacity,
                           bool lossless, const std::string& metadata)
    : ports_(std::move(ports)), out_(path, std::ios::binary | std::ios::trunc), lossless_(lossless), queue_(capacity) {
  ok_ = static_cast<bool>(out_);
  if (ok_) {
    out_.write(kMagic, sizeof(kMagic));
    std::uint32_t crc = 0;
    put(out_, crc, kRecordSchemaVersion);
    put(out_, crc, static_cast<std::uint32_t>(ports_.size()));
    for (const auto& port : ports_) {
      put(out_, crc, port.component);
      put(out_, crc, port.port);
      put(out_, crc, static_cast<std::uint8_t>(port.is_output ? 1 : 0));
      put(out_, crc, static_cast<std::uint8_t>(port.connected ? 1 : 0));
      put(out_, crc, port.sample_bytes);
      put_string(out_, crc, port.name);
      put_string(out_, crc, port.type);
    }
    put(out_, crc, static_cast<std::uint32_t>(metadata.size()));
    put_bytes(out_, crc, metadata.data(), metadata.size());
    put_checksum(out_, crc);
  }
  thread_ = std::thread([this] { drain(); });
}

RecordWriter::~RecordWriter() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void RecordWriter::push(const RecordSlot& slot) noexcept {
  while (!queue_.try_push(slot)) {
    if (!lossless_) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return;
    }
    std::this_thread::yield();
  }
}

void RecordWriter::drain() {
  RecordSlot slot;
  for (;;) {
    bool any = false;
    while (queue_.try_pop(slot)) {
      any = true;
      if (!ok_) continue;
      std::uint32_t crc = 0;
      put(out_, crc, static_cast<std::uint8_t>(slot.kind));
      put(out_, crc, slot.id);
      put(out_, crc, slot.tick);
      put(out_, crc, slot.stamp_ns);
      put(out_, crc, slot.step);
      put(out_, crc, slot.size);
      put_bytes(out_, crc, slot.bytes.data(), slot.size);
      put_checksum(out_, crc);
    }
    if (!any) {
      if (stop_.load(std::memory_order_acquire) && queue_.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  out_.flush();
}

std::optional<RecordedLog> read_record_log(const std::string& path, std::string& error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open " + path;
    return std::nullopt;
  }
  char magic[8] = {};
  if (!in.read(magic, sizeof(magic)) || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    error = path + ": not a hitch record log (bad magic)";
    return std::nullopt;
  }
  RecordedLog log;
  std::uint32_t header_crc = 0;
  std::uint32_t port_count = 0;
  if (!get(in, header_crc, log.schema_version) || !get(in, header_crc, port_count)) {
    error = path + ": truncated header";
    return std::nullopt;
  }
  if (log.schema_version != kRecordSchemaVersion) {
    error = path + ": record schema version " + std::to_string(log.schema_version) + ", this build reads " +
            std::to_string(kRecordSchemaVersion);
    return std::nullopt;
  }
  for (std::uint32_t i = 0; i < port_count; ++i) {
    RecordPortInfo port;
    std::uint8_t is_output = 0;
    std::uint8_t connected = 0;
    if (!get(in, header_crc, port.component) || !get(in, header_crc, port.port) || !get(in, header_crc, is_output) ||
        !get(in, header_crc, connected) || !get(in, header_crc, port.sample_bytes) ||
        !get_string(in, header_crc, port.name) || !get_string(in, header_crc, port.type)) {
      error = path + ": truncated port table";
      return std::nullopt;
    }
    port.is_output = is_output != 0;
    port.connected = connected != 0;
    log.ports.push_back(std::move(port));
  }
  std::uint32_t metadata_bytes = 0;
  if (!get(in, header_crc, metadata_bytes) || metadata_bytes > kMaxRecordMetadataBytes) {
    error = path + ": truncated or oversized metadata";
    return std::nullopt;
  }
  log.metadata.resize(metadata_bytes);
  if (!get_bytes(in, header_crc, log.metadata.data(), metadata_bytes)) {
    error = path + ": truncated metadata";
    return std::nullopt;
  }
  std::uint32_t stored_crc = 0;
  if (!get_checksum(in, stored_crc)) {
    error = path + ": truncated header";
    return std::nullopt;
  }
  if (stored_crc != header_crc) {
    error = path + ": corrupt header (checksum mismatch)";
    return std::nullopt;
  }
  for (;;) {
    std::uint32_t crc = 0;
    std::uint8_t kind = 0;
    if (!get(in, crc, kind)) break;  // clean end of file
    Record record{};
    std::uint32_t size = 0;
    if (!get(in, crc, record.id) || !get(in, crc, record.tick) || !get(in, crc, record.stamp_ns) ||
        !get(in, crc, record.step) || !get(in, crc, size)) {
      error = path + ": truncated record " + std::to_string(log.records.size());
      return std::nullopt;
    }
    if (kind > static_cast<std::uint8_t>(RecordKind::event) || size > kMaxRecordBytes) {
      error = path + ": corrupt record " + std::to_string(log.records.size()) + " (kind or size out of range)";
      return std::nullopt;
    }
    record.bytes.resize(size);
    std::uint32_t stored = 0;
    if (!get_bytes(in, crc, record.bytes.data(), size) || !get_checksum(in, stored)) {
      error = path + ": truncated record " + std::to_string(log.records.size());
      return std::nullopt;
    }
    if (stored != crc) {
      error = path + ": corrupt record " + std::to_string(log.records.size()) + " (checksum mismatch)";
      return std::nullopt;
    }
    record.kind = static_cast<RecordKind>(kind);
    const bool port_record = record.kind == RecordKind::input || record.kind == RecordKind::output ||
                             record.kind == RecordKind::fallback;
    if (port_record && (record.id >= log.ports.size() || log.ports[record.id].sample_bytes != size)) {
      error = path + ": record " + std::to_string(log.records.size()) + " names no port of this size";
      return std::nullopt;
    }
    if (record.kind == RecordKind::event && size != sizeof(Event)) {
      error = path + ": record " + std::to_string(log.records.size()) + " is an event of the wrong size";
      return std::nullopt;
    }
    log.records.push_back(std::move(record));
  }
  return log;
}

}  // namespace hitch::rt
