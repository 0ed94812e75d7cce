#include "framework/mcap/mcap_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "framework/checksum/crc32.hpp"

namespace hitch::mcap {

using checksum::crc32;
using checksum::crc32_update;

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::size_t kMagicSize = 8;

enum Opcode : unsigned char {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Little-endian primitives, as the specification defines them.
void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
void put_u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
}
void put_string(std::string& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
void put_map(std::string& out, const KeyValues& map) {
  std::string body;
  // A map's keys are sorted on the wire so that equal maps give equal bytes.
  KeyValues sorted = map;
  std::sort(sorted.begin(), sorted.end());
  for (const auto& [k, v] : sorted) {
    put_string(body, k);
    put_string(body, v);
  }
  put_u32(out, static_cast<std::uint32_t>(body.size()));
  out += body;
}
// A record: opcode, content length (u64), content.
std::string record(Opcode op, const std::string& content) {
  std::string out;
  out.reserve(9 + content.size());
  put_u8(out, op);
  put_u64(out, content.size());
  out += content;
  return out;
}

std::string schema_record(std::uint16_t id, std::string_view name, std::string_view encoding, std::string_view data) {
  std::string c;
  put_u16(c, id);
  put_string(c, name);
  put_string(c, encoding);
  put_u32(c, static_cast<std::uint32_t>(data.size()));
  c.append(data);
  return record(kSchema, c);
}

std::string channel_record(std::uint16_t id, std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
                           const KeyValues& metadata) {
  std::string c;
  put_u16(c, id);
  put_u16(c, schema_id);
  put_string(c, topic);
  put_string(c, encoding);
  put_map(c, metadata);
  return record(kChannel, c);
}

}  // namespace

Writer::~Writer() {
  if (file_ != nullptr) {
    std::string ignored;
    close(ignored);
  }
}

bool Writer::open(const std::string& path, const WriterOptions& options, std::string& error) {
  if (file_ != nullptr) {
    error = "an MCAP writer is already open on " + path_;
    return false;
  }
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr) {
    error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  path_ = path;
  options_ = options;
  failed_ = false;
  position_ = 0;
  data_crc_ = 0;
  write_data(std::string(kMagic, kMagicSize));
  std::string header;
  put_string(header, options.profile);
  put_string(header, options.library);
  write_data(record(kHeader, header));
  chunk_.reserve(options.chunk_bytes + 4096);
  return ok();
}

void Writer::write_raw(const std::string& bytes) {
  if (file_ == nullptr || failed_) return;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) failed_ = true;
  position_ += bytes.size();
}

void Writer::write_data(const std::string& bytes) {
  data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  write_raw(bytes);
}

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  if (file_ == nullptr || schemas_.size() >= 0xFFFE) return 0;
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::string(name), std::string(encoding), std::string(data)});
  // Outside any chunk, so a streaming reader knows it before the first message that needs it.
  flush_chunk();
  write_data(schema_record(id, name, encoding, data));
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                                  const KeyValues& metadata) {
  if (file_ == nullptr || channels_.size() >= 0xFFFE || schema_id > schemas_.size()) return 0;
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, std::string(topic), std::string(message_encoding), metadata});
  flush_chunk();
  write_data(channel_record(id, schema_id, topic, message_encoding, metadata));
  return id;
}

void Writer::add_metadata(std::string_view name, const KeyValues& metadata) {
  if (file_ == nullptr) return;
  flush_chunk();
  std::string c;
  put_string(c, name);
  put_map(c, metadata);
  const std::string rec = record(kMetadata, c);
  metadata_indexes_.push_back({position_, rec.size(), std::string(name)});
  write_data(rec);
}

bool Writer::write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                   std::string_view data) {
  if (file_ == nullptr || channel_id == 0 || channel_id > channels_.size()) return false;
  Channel& channel = channels_[channel_id - 1U];
  std::string c;
  c.reserve(22 + data.size());
  put_u16(c, channel_id);
  put_u32(c, channel.next_sequence++);
  put_u64(c, log_time_ns);
  put_u64(c, publish_time_ns);
  c.append(data);
  if (chunk_messages_.empty()) {
    chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  }
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  chunk_messages_[channel_id].emplace_back(log_time_ns, chunk_.size());
  chunk_ += record(kMessage, c);
  if (message_count_ == 0) message_start_ns_ = message_end_ns_ = log_time_ns;
  message_start_ns_ = std::min(message_start_ns_, log_time_ns);
  message_end_ns_ = std::max(message_end_ns_, log_time_ns);
  ++message_count_;
  ++channel.message_count;
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
  return true;
}

void Writer::flush_chunk() {
  if (chunk_messages_.empty()) return;
  ChunkIndex index{};
  index.start_ns = chunk_start_ns_;
  index.end_ns = chunk_end_ns_;
  index.offset = position_;
  index.records_size = chunk_.size();
  std::string c;
  put_u64(c, chunk_start_ns_);
  put_u64(c, chunk_end_ns_);
  put_u64(c, chunk_.size());                // uncompressed size
  put_u32(c, crc32(chunk_));                // uncompressed CRC
  put_string(c, "");                        // no compression
  put_u64(c, chunk_.size());
  c += chunk_;
  const std::string chunk = record(kChunk, c);
  index.length = chunk.size();
  write_data(chunk);
  const std::uint64_t indexes_start = position_;
  for (auto& [channel_id, entries] : chunk_messages_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::string m;
    put_u16(m, channel_id);
    put_u32(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time_ns, offset] : entries) {
      put_u64(m, time_ns);
      put_u64(m, offset);
    }
    index.message_index_offsets[channel_id] = position_;
    write_data(record(kMessageIndex, m));
  }
  index.message_index_length = position_ - indexes_start;
  chunk_indexes_.push_back(std::move(index));
  chunk_.clear();
  chunk_messages_.clear();
}

bool Writer::close(std::string& error) {
  if (file_ == nullptr) {
    error = "the MCAP writer is not open";
    return false;
  }
  flush_chunk();
  {
    std::string c;
    put_u32(c, data_crc_);
    write_raw(record(kDataEnd, c));
  }
  const std::uint64_t summary_start = position_;
  std::uint32_t summary_crc = 0;
  auto summary = [&](const std::string& bytes) {
    summary_crc = crc32_update(summary_crc, bytes.data(), bytes.size());
    write_raw(bytes);
  };
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = position_;
    for (const auto& r : records) summary(r);
    groups.push_back({op, start, position_ - start});
  };
  {
    std::vector<std::string> records;
    for (const auto& s : schemas_) records.push_back(schema_record(s.id, s.name, s.encoding, s.data));
    group(kSchema, records);
  }
  {
    std::vector<std::string> records;
    for (const auto& ch : channels_) {
      records.push_back(channel_record(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata));
    }
    group(kChannel, records);
  }
  {
    std::string c;
    put_u64(c, message_count_);
    put_u16(c, static_cast<std::uint16_t>(schemas_.size()));
    put_u32(c, static_cast<std::uint32_t>(channels_.size()));
    put_u32(c, 0);  // attachments
    put_u32(c, static_cast<std::uint32_t>(metadata_indexes_.size()));
    put_u32(c, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put_u64(c, message_start_ns_);
    put_u64(c, message_end_ns_);
    std::string counts;
    for (const auto& ch : channels_) {
      put_u16(counts, ch.id);
      put_u64(counts, ch.message_count);
    }
    put_u32(c, static_cast<std::uint32_t>(counts.size()));
    c += counts;
    group(kStatistics, {record(kStatistics, c)});
  }
  {
    std::vector<std::string> records;
    for (const auto& m : metadata_indexes_) {
      std::string c;
      put_u64(c, m.offset);
      put_u64(c, m.length);
      put_string(c, m.name);
      records.push_back(record(kMetadataIndex, c));
    }
    group(kMetadataIndex, records);
  }
  {
    std::vector<std::string> records;
    for (const auto& ci : chunk_indexes_) {
      std::string c;
      put_u64(c, ci.start_ns);
      put_u64(c, ci.end_ns);
      put_u64(c, ci.offset);
      put_u64(c, ci.length);
      std::string offsets;
      for (const auto& [channel_id, offset] : ci.message_index_offsets) {
        put_u16(offsets, channel_id);
        put_u64(offsets, offset);
      }
      put_u32(c, static_cast<std::uint32_t>(offsets.size()));
      c += offsets;
      put_u64(c, ci.message_index_length);
      put_string(c, "");
      put_u64(c, ci.records_size);  // compressed size: stored as is
      put_u64(c, ci.records_size);  // uncompressed size
      records.push_back(record(kChunkIndex, c));
    }
    group(kChunkIndex, records);
  }
  const std::uint64_t summary_offset_start = position_;
  for (const auto& g : groups) {
    std::string c;
    put_u8(c, g.op);
    put_u64(c, g.start);
    put_u64(c, g.length);
    summary(record(kSummaryOffset, c));
  }
  // The footer's CRC covers the summary and the footer up to the CRC itself.
  std::string footer;
  put_u8(footer, kFooter);
  put_u64(footer, 8 + 8 + 4);
  put_u64(footer, summary_start);
  put_u64(footer, summary_offset_start);
  summary_crc = crc32_update(summary_crc, footer.data(), footer.size());
  put_u32(footer, summary_crc);
  write_raw(footer);
  write_raw(std::string(kMagic, kMagicSize));
  const bool flushed = std::fflush(file_) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (failed_ || !flushed || !closed) {
    error = "writing " + path_ + " failed";
    return false;
  }
  return true;
}

}  // namespace hitch::mcap
