#pragma once
// Writes an MCAP file (https://mcap.dev/spec, format version 0): the magic, a Header, then
// Schema and Channel records and the messages in uncompressed Chunks, each followed by its
// Message Index records; at close a Data End record with the data section's CRC-32, the summary
// section (Schema, Channel, Statistics, Metadata Index and Chunk Index records, one Summary
// Offset per group) and the Footer with the summary's CRC-32. A reader can then seek by time
// and channel (the indexed reader) or stream it; a file cut short by a crash still streams up
// to its last complete chunk.
//
// Not for a real-time thread: it allocates and writes to a file. Messages of one channel are
// expected in log-time order (the message indexes are sorted by time either way).
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace hitch::mcap {

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct WriterOptions {
  std::string profile;              // "" or a well-known profile ("ros2", ...)
  std::string library = "hitch";    // who wrote the file
  std::size_t chunk_bytes = 1 << 20;  // a chunk is closed once its records reach this size
};

class Writer {
 public:
  Writer() = default;
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Creates (truncates) the file and writes the magic and the header.
  bool open(const std::string& path, const WriterOptions& options, std::string& error);
  bool ok() const noexcept { return file_ != nullptr && !failed_; }

  // Ids start at 1 (a channel's schema id 0 means "no schema"). Returns 0 when not open.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view message_encoding,
                            const KeyValues& metadata = {});
  // A Metadata record (name and key-value pairs), indexed in the summary.
  void add_metadata(std::string_view name, const KeyValues& metadata);
  // One message; its sequence number counts per channel from 0. An unknown channel is refused
  // (false) and nothing is written.
  bool write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);

  // Closes the last chunk, writes the summary and the footer. False when any write failed.
  bool close(std::string& error);

  std::uint64_t message_count() const noexcept { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    KeyValues metadata;
    std::uint32_t next_sequence = 0;
    std::uint64_t message_count = 0;
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length, records_size;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };

  void write_data(const std::string& bytes);  // to the file, counted in the data section's CRC
  void write_raw(const std::string& bytes);
  void flush_chunk();

  std::FILE* file_ = nullptr;
  bool failed_ = false;
  std::string path_;
  WriterOptions options_;
  std::uint64_t position_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  // The open chunk: its records, and per channel (time, offset in the records) for its index.
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::uint64_t message_count_ = 0;
  std::uint64_t message_start_ns_ = 0, message_end_ns_ = 0;
};

}  // namespace hitch::mcap
