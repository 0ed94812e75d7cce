#pragma once
// candump's log format (`candump -L`, and the files of `candump -l`), which can-utils'
// canplayer, log2asc and log2long read:
//
//     (1700000000.123456) can0 123#DEADBEEF
//
// seconds zero-padded to 10 digits, microseconds to 6; ids as 3 upper-case hex digits
// (11-bit) or 8 (29-bit, and error frames with CAN_ERR_FLAG); data as upper-case hex pairs;
// `R` and an optional dlc digit for remote frames; `_X` for a len8_dlc of 9..15. CAN FD
// (`##`) is refused with its own status. Formatting and parsing never allocate.
#include <linux/can.h>
#include <net/if.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <string_view>

namespace hitch::can {

struct CandumpRecord {
  std::uint64_t timestamp_s = 0;
  std::uint32_t timestamp_us = 0;   // 0..999999
  char interface_name[IFNAMSIZ]{};  // NUL-terminated
  can_frame frame{};
};

enum class CandumpParseStatus : std::uint8_t {
  kOk,
  kBlank,               // an empty line: nothing to read
  kBadTimestamp,        // not "(seconds.microseconds)" with 6 microsecond digits
  kBadInterface,        // missing, or longer than IFNAMSIZ - 1
  kBadId,               // not 3 or 8 hex digits, or beyond its format
  kBadData,             // odd digit count, non-hex, more than 8 bytes, bad RTR dlc or len8_dlc
  kCanFdUnsupported,    // "##": a CAN FD frame
  kTrailingCharacters,  // something after the frame
  kLineTooLong,         // longer than any line candump writes (reader only)
};

const char* to_string(CandumpParseStatus status) noexcept;

// Parses one line (without its newline; a trailing '\r' is refused as trailing characters).
CandumpParseStatus parse_candump_line(std::string_view line, CandumpRecord& out) noexcept;

// The longest line format_candump_line writes, without the newline.
inline constexpr std::size_t kCandumpMaxLineLength = 2 + 20 + 1 + 6 + 1 + (IFNAMSIZ - 1) + 1 + 8 + 1 + 16 + 2;

// Writes the record as candump writes it, without a newline; returns the length, or 0 if
// `out` is too small or the record cannot be written (dlc > 8, microseconds >= 10^6).
std::size_t format_candump_line(const CandumpRecord& record, std::span<char> out) noexcept;

// Appends records to a log file, one line each, as candump -l does.
class CandumpWriter {
 public:
  CandumpWriter() = default;
  ~CandumpWriter();
  CandumpWriter(const CandumpWriter&) = delete;
  CandumpWriter& operator=(const CandumpWriter&) = delete;

  bool open(const std::string& path, std::string& error);
  bool write(const CandumpRecord& record) noexcept;  // false on a formatting or I/O error
  bool flush() noexcept;
  void close() noexcept;

 private:
  std::FILE* file_ = nullptr;
};

// Reads a log line by line; every line that does not parse is reported with its number.
class CandumpReader {
 public:
  CandumpReader() = default;
  ~CandumpReader();
  CandumpReader(const CandumpReader&) = delete;
  CandumpReader& operator=(const CandumpReader&) = delete;

  bool open(const std::string& path, std::string& error);

  enum class Next : std::uint8_t { kRecord, kBadLine, kEnd, kIoError };
  // kRecord: `out` holds the next record. kBadLine: status() says why, line_number() where.
  // Blank lines are skipped.
  Next next(CandumpRecord& out) noexcept;
  CandumpParseStatus status() const noexcept { return status_; }
  std::size_t line_number() const noexcept { return line_number_; }

 private:
  std::FILE* file_ = nullptr;
  char line_[512]{};
  std::size_t line_number_ = 0;
  CandumpParseStatus status_ = CandumpParseStatus::kOk;
};

}  // namespace hitch::can
