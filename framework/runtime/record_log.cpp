#include "framework/runtime/record_log.hpp"

#include <chrono>
#include <cstring>

#include "framework/runtime/event.hpp"

namespace hitch::rt {
namespace {

constexpr char kMagic[8] = {'H', 'I', 'T', 'C', 'H', 'R', 'E', 'C'};

template <typename T>
void put(std::ofstream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}
void put_string(std::ofstream& out, const std::string& text) {
  put(out, static_cast<std::uint16_t>(text.size()));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}
template <typename T>
bool get(std::ifstream& in, T& value) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&value), sizeof(T)));
}
bool get_string(std::ifstream& in, std::string& text) {
  std::uint16_t size = 0;
  if (!get(in, size)) return false;
  text.resize(size);
  return static_cast<bool>(in.read(text.data(), size));
}

}  // namespace

RecordWriter::RecordWriter(const std::string& path, std::vector<RecordPortInfo> ports, std::size_t capacity,
                           bool lossless, const std::string& metadata)
    : ports_(std::move(ports)), out_(path, std::ios::binary | std::ios::trunc), lossless_(lossless), queue_(capacity) {
  ok_ = static_cast<bool>(out_);
  if (ok_) {
    out_.write(kMagic, sizeof(kMagic));
    put(out_, kRecordSchemaVersion);
    put(out_, static_cast<std::uint32_t>(ports_.size()));
    for (const auto& port : ports_) {
      put(out_, port.component);
      put(out_, port.port);
      put(out_, static_cast<std::uint8_t>(port.is_output ? 1 : 0));
      put(out_, static_cast<std::uint8_t>(port.connected ? 1 : 0));
      put(out_, port.sample_bytes);
      put_string(out_, port.name);
      put_string(out_, port.type);
    }
    put(out_, static_cast<std::uint32_t>(metadata.size()));
    out_.write(metadata.data(), static_cast<std::streamsize>(metadata.size()));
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
      put(out_, static_cast<std::uint8_t>(slot.kind));
      put(out_, slot.id);
      put(out_, slot.tick);
      put(out_, slot.stamp_ns);
      put(out_, slot.step);
      put(out_, slot.size);
      out_.write(reinterpret_cast<const char*>(slot.bytes.data()), slot.size);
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
  std::uint32_t port_count = 0;
  if (!get(in, log.schema_version) || !get(in, port_count)) {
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
    if (!get(in, port.component) || !get(in, port.port) || !get(in, is_output) || !get(in, connected) ||
        !get(in, port.sample_bytes) ||
        !get_string(in, port.name) || !get_string(in, port.type)) {
      error = path + ": truncated port table";
      return std::nullopt;
    }
    port.is_output = is_output != 0;
    port.connected = connected != 0;
    log.ports.push_back(std::move(port));
  }
  std::uint32_t metadata_bytes = 0;
  if (!get(in, metadata_bytes) || metadata_bytes > kMaxRecordMetadataBytes) {
    error = path + ": truncated or oversized metadata";
    return std::nullopt;
  }
  log.metadata.resize(metadata_bytes);
  if (metadata_bytes > 0 && !in.read(log.metadata.data(), metadata_bytes)) {
    error = path + ": truncated metadata";
    return std::nullopt;
  }
  for (;;) {
    std::uint8_t kind = 0;
    if (!get(in, kind)) break;  // clean end of file
    Record record{};
    std::uint32_t size = 0;
    if (kind > static_cast<std::uint8_t>(RecordKind::event) || !get(in, record.id) || !get(in, record.tick) ||
        !get(in, record.stamp_ns) || !get(in, record.step) || !get(in, size) || size > kMaxRecordBytes) {
      error = path + ": bad or truncated record " + std::to_string(log.records.size());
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
    record.bytes.resize(size);
    if (size > 0 && !in.read(reinterpret_cast<char*>(record.bytes.data()), size)) {
      error = path + ": truncated record " + std::to_string(log.records.size());
      return std::nullopt;
    }
    log.records.push_back(std::move(record));
  }
  return log;
}

}  // namespace hitch::rt
