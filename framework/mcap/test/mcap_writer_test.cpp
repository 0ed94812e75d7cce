#include "framework/mcap/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>

#include "framework/checksum/crc32.hpp"

namespace hitch::mcap {
using checksum::crc32;

namespace {

// A reader of just enough of the format to check what the writer wrote, independent of it.
struct Bytes {
  std::string data;
  std::uint64_t u(std::size_t at, int n) const {
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(data.at(at + static_cast<std::size_t>(i)));
    return v;
  }
  std::string str(std::size_t& at) const {
    const auto n = u(at, 4);
    std::string s = data.substr(at + 4, n);
    at += 4 + n;
    return s;
  }
};

struct Record {
  unsigned op;
  std::size_t offset;   // of the opcode
  std::size_t content;  // offset of the content
  std::uint64_t length;
};

std::vector<Record> records(const Bytes& b, std::size_t from, std::size_t to) {
  std::vector<Record> out;
  std::size_t at = from;
  while (at < to) {
    Record r{static_cast<unsigned char>(b.data.at(at)), at, at + 9, b.u(at + 1, 8)};
    out.push_back(r);
    at = r.content + r.length;
  }
  EXPECT_EQ(at, to);
  return out;
}

Bytes read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return Bytes{out.str()};
}

class McapWriterTest : public ::testing::Test {
 protected:
  std::string path_ = (std::filesystem::temp_directory_path() /
                       ("hitch_mcap_test_" + std::to_string(::getpid()) + ".mcap")).string();
  void TearDown() override { std::filesystem::remove(path_); }
};

TEST_F(McapWriterTest, WritesMagicRecordsSummaryAndValidCrcs) {
  Writer w;
  std::string error;
  ASSERT_TRUE(w.open(path_, {"", "hitch-test", 200}, error)) << error;
  const auto schema = w.add_schema("hitch.Sample", "jsonschema", R"({"type":"object"})");
  const auto a = w.add_channel(schema, "/a", "json", {{"k", "v"}});
  const auto b = w.add_channel(schema, "/b", "json");
  ASSERT_EQ(schema, 1);
  ASSERT_EQ(a, 1);
  ASSERT_EQ(b, 2);
  w.add_metadata("run", {{"seed", "7"}});
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(w.write(a, 1000U * static_cast<std::uint64_t>(i), 5, R"({"i":)" + std::to_string(i) + "}"));
    if (i % 4 == 0) {
      ASSERT_TRUE(w.write(b, 1000U * static_cast<std::uint64_t>(i) + 1, 5, "{}"));
    }
  }
  EXPECT_FALSE(w.write(9, 0, 0, "{}"));
  EXPECT_EQ(w.message_count(), 25U);
  ASSERT_TRUE(w.close(error)) << error;

  const Bytes f = read_file(path_);
  const std::string magic("\x89MCAP0\r\n", 8);
  ASSERT_GT(f.data.size(), 16U + 29U);
  EXPECT_EQ(f.data.substr(0, 8), magic);
  EXPECT_EQ(f.data.substr(f.data.size() - 8), magic);

  // Footer: summary start, summary offset start, CRC over summary + footer prefix.
  const std::size_t footer = f.data.size() - 8 - 29;
  ASSERT_EQ(static_cast<unsigned char>(f.data[footer]), 0x02);
  const auto summary_start = f.u(footer + 9, 8);
  const auto summary_offset_start = f.u(footer + 17, 8);
  EXPECT_EQ(f.u(footer + 25, 4), crc32(f.data.substr(summary_start, footer + 25 - summary_start)));

  // Data section: records up to Data End, whose CRC covers everything before it.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(static_cast<unsigned char>(f.data[data_end]), 0x0F);
  EXPECT_EQ(f.u(data_end + 9, 4), crc32(f.data.substr(0, data_end)));
  const auto data = records(f, 8, data_end);
  ASSERT_FALSE(data.empty());
  EXPECT_EQ(data[0].op, 0x01U);
  std::size_t at = data[0].content;
  EXPECT_EQ(f.str(at), "");
  EXPECT_EQ(f.str(at), "hitch-test");

  // Every chunk: its CRC, then message indexes whose offsets land on that channel's messages.
  int chunks = 0;
  std::map<std::uint64_t, int> messages_per_channel;
  std::vector<std::size_t> chunk_offsets;
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (data[i].op != 0x06) continue;
    ++chunks;
    chunk_offsets.push_back(data[i].offset);
    const std::size_t c = data[i].content;
    const auto uncompressed = f.u(c + 16, 8);
    const auto crc = f.u(c + 24, 4);
    std::size_t s = c + 28;
    EXPECT_EQ(f.str(s), "");
    ASSERT_EQ(f.u(s, 8), uncompressed);
    const std::string inner = f.data.substr(s + 8, uncompressed);
    EXPECT_EQ(crc32(inner), crc);
    for (std::size_t j = i + 1; j < data.size() && data[j].op == 0x07; ++j) {
      const std::size_t m = data[j].content;
      const auto channel = f.u(m, 2);
      const auto n = f.u(m + 2, 4) / 16;
      for (std::uint64_t e = 0; e < n; ++e) {
        const auto time = f.u(m + 6 + 16 * e, 8);
        const auto offset = f.u(m + 14 + 16 * e, 8);
        const std::size_t msg = s + 8 + offset;
        ASSERT_EQ(static_cast<unsigned char>(f.data[msg]), 0x05);
        EXPECT_EQ(f.u(msg + 9, 2), channel);
        EXPECT_EQ(f.u(msg + 15, 8), time);
        ++messages_per_channel[channel];
      }
    }
  }
  EXPECT_GT(chunks, 1) << "200-byte chunks: the 25 messages span several";
  EXPECT_EQ(messages_per_channel[1], 20);
  EXPECT_EQ(messages_per_channel[2], 5);

  // Summary: groups as the summary offsets say; statistics agree.
  const auto summary = records(f, summary_start, summary_offset_start);
  const auto offsets = records(f, summary_offset_start, footer);
  ASSERT_EQ(offsets.size(), 5U);  // schema, channel, statistics, metadata index, chunk index
  std::map<unsigned, int> count;
  for (const auto& r : summary) ++count[r.op];
  EXPECT_EQ(count[0x03], 1);
  EXPECT_EQ(count[0x04], 2);
  EXPECT_EQ(count[0x0B], 1);
  EXPECT_EQ(count[0x0D], 1);
  EXPECT_EQ(count[0x08], chunks);
  for (const auto& o : offsets) {
    const auto op = f.u(o.content, 1);
    const auto start = f.u(o.content + 1, 8);
    const auto length = f.u(o.content + 9, 8);
    ASSERT_EQ(f.u(start, 1), op);
    for (const auto& r : records(f, start, start + length)) EXPECT_EQ(r.op, op);
  }
  for (const auto& r : summary) {
    if (r.op == 0x0B) {
      EXPECT_EQ(f.u(r.content, 8), 25U);          // messages
      EXPECT_EQ(f.u(r.content + 8, 2), 1U);       // schemas
      EXPECT_EQ(f.u(r.content + 10, 4), 2U);      // channels
      EXPECT_EQ(f.u(r.content + 18, 4), 1U);      // metadata
      EXPECT_EQ(f.u(r.content + 22, 4), static_cast<std::uint64_t>(chunks));
      EXPECT_EQ(f.u(r.content + 26, 8), 0U);      // first log time
      EXPECT_EQ(f.u(r.content + 34, 8), 19000U);  // last
      EXPECT_EQ(f.u(r.content + 42, 4), 20U);     // two (id, count) pairs
      EXPECT_EQ(f.u(r.content + 48, 8), 20U);
      EXPECT_EQ(f.u(r.content + 58, 8), 5U);
    }
    if (r.op == 0x08) {
      const auto chunk_start = f.u(r.content + 16, 8);
      EXPECT_NE(std::find(chunk_offsets.begin(), chunk_offsets.end(), chunk_start), chunk_offsets.end());
      EXPECT_EQ(f.data.at(chunk_start), 0x06);
    }
  }
}

TEST_F(McapWriterTest, UnwritableFileIsAnErrorNotACrash) {
  Writer w;
  std::string error;
  EXPECT_FALSE(w.open("/nonexistent-dir/run.mcap", {}, error));
  EXPECT_NE(error.find("/nonexistent-dir/run.mcap"), std::string::npos) << error;
  EXPECT_EQ(w.add_schema("x", "jsonschema", "{}"), 0);
  EXPECT_FALSE(w.write(1, 0, 0, "{}"));
  EXPECT_FALSE(w.close(error));
}

TEST_F(McapWriterTest, FileWithoutMessagesIsStillComplete) {
  Writer w;
  std::string error;
  ASSERT_TRUE(w.open(path_, {}, error)) << error;
  ASSERT_TRUE(w.close(error)) << error;
  const Bytes f = read_file(path_);
  const std::size_t footer = f.data.size() - 8 - 29;
  const auto summary_start = f.u(footer + 9, 8);
  EXPECT_EQ(f.u(footer + 25, 4), crc32(f.data.substr(summary_start, footer + 25 - summary_start)));
}

}  // namespace
}  // namespace hitch::mcap
