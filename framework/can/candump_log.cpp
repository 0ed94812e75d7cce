#include "framework/can/candump_log.hpp"

#include "framework/can/can_frame_compat.hpp"

#include <cerrno>
#include <cstring>

namespace hitch::can {

const char* to_string(CandumpParseStatus status) noexcept {
  switch (status) {
    case CandumpParseStatus::kOk: return "ok";
    case CandumpParseStatus::kBlank: return "blank";
    case CandumpParseStatus::kBadTimestamp: return "bad_timestamp";
    case CandumpParseStatus::kBadInterface: return "bad_interface";
    case CandumpParseStatus::kBadId: return "bad_id";
    case CandumpParseStatus::kBadData: return "bad_data";
    case CandumpParseStatus::kCanFdUnsupported: return "can_fd_unsupported";
    case CandumpParseStatus::kTrailingCharacters: return "trailing_characters";
    case CandumpParseStatus::kLineTooLong: return "line_too_long";
  }
  return "unknown";
}

namespace {

int hex_value(char c) noexcept {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

constexpr char kHexDigits[] = "0123456789ABCDEF";

// A cursor over the line: every read checks the end.
struct Cursor {
  std::string_view text;
  std::size_t at = 0;
  bool done() const noexcept { return at >= text.size(); }
  char peek() const noexcept { return done() ? '\0' : text[at]; }
  bool take(char c) noexcept {
    if (peek() != c || done()) return false;
    ++at;
    return true;
  }
};

CandumpParseStatus parse_timestamp(Cursor& in, CandumpRecord& out) noexcept {
  if (!in.take('(')) return CandumpParseStatus::kBadTimestamp;
  std::uint64_t seconds = 0;
  std::size_t digits = 0;
  while (is_digit(in.peek())) {
    if (++digits > 19) return CandumpParseStatus::kBadTimestamp;  // fits in 64 bits
    seconds = seconds * 10 + static_cast<std::uint64_t>(in.peek() - '0');
    ++in.at;
  }
  if (digits == 0 || !in.take('.')) return CandumpParseStatus::kBadTimestamp;
  std::uint32_t micros = 0;
  for (int i = 0; i < 6; ++i) {
    if (!is_digit(in.peek())) return CandumpParseStatus::kBadTimestamp;
    micros = micros * 10 + static_cast<std::uint32_t>(in.peek() - '0');
    ++in.at;
  }
  if (!in.take(')')) return CandumpParseStatus::kBadTimestamp;
  out.timestamp_s = seconds;
  out.timestamp_us = micros;
  return CandumpParseStatus::kOk;
}

CandumpParseStatus parse_interface(Cursor& in, CandumpRecord& out) noexcept {
  // candump right-aligns interface names to the longest one it listens on: any spaces.
  if (!in.take(' ')) return CandumpParseStatus::kBadInterface;
  while (in.take(' ')) {
  }
  std::size_t length = 0;
  while (!in.done() && in.peek() != ' ') {
    const char c = in.peek();
    if (c < '!' || c > '~' || length == IFNAMSIZ - 1) return CandumpParseStatus::kBadInterface;
    out.interface_name[length++] = c;
    ++in.at;
  }
  out.interface_name[length] = '\0';
  if (length == 0 || !in.take(' ')) return CandumpParseStatus::kBadInterface;
  return CandumpParseStatus::kOk;
}

CandumpParseStatus parse_id(Cursor& in, can_frame& frame) noexcept {
  std::uint32_t value = 0;
  std::size_t digits = 0;
  while (hex_value(in.peek()) >= 0) {
    if (++digits > 8) return CandumpParseStatus::kBadId;
    value = (value << 4) | static_cast<std::uint32_t>(hex_value(in.peek()));
    ++in.at;
  }
  if (!in.take('#')) return CandumpParseStatus::kBadId;
  if (digits == 3) {
    if (value > CAN_SFF_MASK) return CandumpParseStatus::kBadId;
    frame.can_id = value;
  } else if (digits == 8) {
    if ((value & CAN_ERR_FLAG) != 0) {
      if ((value & ~(CAN_ERR_FLAG | CAN_ERR_MASK)) != 0) return CandumpParseStatus::kBadId;
      frame.can_id = value;
    } else {
      if (value > CAN_EFF_MASK) return CandumpParseStatus::kBadId;
      frame.can_id = value | CAN_EFF_FLAG;
    }
  } else {
    return CandumpParseStatus::kBadId;
  }
  return CandumpParseStatus::kOk;
}

CandumpParseStatus parse_data(Cursor& in, can_frame& frame) noexcept {
  if (in.peek() == '#') return CandumpParseStatus::kCanFdUnsupported;
  if (in.peek() == 'R' || in.peek() == 'r') {
    if ((frame.can_id & CAN_ERR_FLAG) != 0) return CandumpParseStatus::kBadData;
    ++in.at;
    frame.can_id |= CAN_RTR_FLAG;
    if (is_digit(in.peek())) {
      const int dlc = in.peek() - '0';
      if (dlc > CAN_MAX_DLEN) return CandumpParseStatus::kBadData;
      set_frame_length(frame, static_cast<std::uint8_t>(dlc));
      ++in.at;
    }
    return in.done() ? CandumpParseStatus::kOk : CandumpParseStatus::kTrailingCharacters;
  }
  std::uint8_t length = 0;
  while (!in.done() && in.peek() != '_') {
    if (length > 0 && in.peek() == '.') ++in.at;  // can-utils accepts '.' between bytes
    const int high = hex_value(in.peek());
    if (high < 0) {
      // After whole bytes, a blank starts something that is not part of the frame.
      const bool blank = in.peek() == ' ' || in.peek() == '\t' || in.peek() == '\r';
      return blank && in.peek() != '\0' ? CandumpParseStatus::kTrailingCharacters : CandumpParseStatus::kBadData;
    }
    ++in.at;
    const int low = hex_value(in.peek());
    if (low < 0 || length == CAN_MAX_DLEN) return CandumpParseStatus::kBadData;
    ++in.at;
    frame.data[length++] = static_cast<std::uint8_t>((high << 4) | low);
  }
  set_frame_length(frame, length);
  if (in.take('_')) {
    const int dlc = hex_value(in.peek());
    if (length != CAN_MAX_DLEN || dlc <= CAN_MAX_DLEN) return CandumpParseStatus::kBadData;
    set_frame_len8_dlc(frame, static_cast<std::uint8_t>(dlc));
    ++in.at;
  }
  return in.done() ? CandumpParseStatus::kOk : CandumpParseStatus::kTrailingCharacters;
}

}  // namespace

CandumpParseStatus parse_candump_line(std::string_view line, CandumpRecord& out) noexcept {
  out = CandumpRecord{};
  if (line.empty()) return CandumpParseStatus::kBlank;
  Cursor in{line};
  if (const auto status = parse_timestamp(in, out); status != CandumpParseStatus::kOk) return status;
  if (const auto status = parse_interface(in, out); status != CandumpParseStatus::kOk) return status;
  if (const auto status = parse_id(in, out.frame); status != CandumpParseStatus::kOk) return status;
  return parse_data(in, out.frame);
}

std::size_t format_candump_line(const CandumpRecord& record, std::span<char> out) noexcept {
  const can_frame& frame = record.frame;
  const bool remote = (frame.can_id & CAN_RTR_FLAG) != 0 && (frame.can_id & CAN_ERR_FLAG) == 0;
  if (frame_length(frame) > CAN_MAX_DLEN || record.timestamp_us > 999'999) return 0;
  const std::size_t name_length = ::strnlen(record.interface_name, IFNAMSIZ);
  if (name_length == 0 || name_length == IFNAMSIZ) return 0;
  char buffer[kCandumpMaxLineLength + 1];
  std::size_t n = 0;
  buffer[n++] = '(';
  char digits[20];
  std::size_t count = 0;
  std::uint64_t seconds = record.timestamp_s;
  do {
    digits[count++] = static_cast<char>('0' + seconds % 10);
    seconds /= 10;
  } while (seconds != 0);
  for (std::size_t pad = count; pad < 10; ++pad) buffer[n++] = '0';
  while (count > 0) buffer[n++] = digits[--count];
  buffer[n++] = '.';
  std::uint32_t micros = record.timestamp_us;
  for (int i = 5; i >= 0; --i) {
    buffer[n + static_cast<std::size_t>(i)] = static_cast<char>('0' + micros % 10);
    micros /= 10;
  }
  n += 6;
  buffer[n++] = ')';
  buffer[n++] = ' ';
  std::memcpy(buffer + n, record.interface_name, name_length);
  n += name_length;
  buffer[n++] = ' ';
  std::uint32_t id = 0;
  int id_digits = 0;
  if ((frame.can_id & CAN_ERR_FLAG) != 0) {
    id = frame.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG);
    id_digits = 8;
  } else if ((frame.can_id & CAN_EFF_FLAG) != 0) {
    id = frame.can_id & CAN_EFF_MASK;
    id_digits = 8;
  } else {
    id = frame.can_id & CAN_SFF_MASK;
    id_digits = 3;
  }
  for (int i = id_digits - 1; i >= 0; --i) buffer[n++] = kHexDigits[(id >> (4 * i)) & 0xF];
  buffer[n++] = '#';
  if (remote) {
    buffer[n++] = 'R';
    if (frame_length(frame) > 0) buffer[n++] = kHexDigits[frame_length(frame)];
  } else {
    for (std::size_t i = 0; i < frame_length(frame); ++i) {
      buffer[n++] = kHexDigits[frame.data[i] >> 4];
      buffer[n++] = kHexDigits[frame.data[i] & 0xF];
    }
    if (frame_length(frame) == CAN_MAX_DLEN && frame_len8_dlc(frame) > CAN_MAX_DLEN && frame_len8_dlc(frame) <= 15) {
      buffer[n++] = '_';
      buffer[n++] = kHexDigits[frame_len8_dlc(frame)];
    }
  }
  if (n > out.size()) return 0;
  std::memcpy(out.data(), buffer, n);
  return n;
}

CandumpWriter::~CandumpWriter() { close(); }

bool CandumpWriter::open(const std::string& path, std::string& error) {
  close();
  file_ = std::fopen(path.c_str(), "w");
  if (file_ == nullptr) {
    error = "candump log " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

bool CandumpWriter::write(const CandumpRecord& record) noexcept {
  if (file_ == nullptr) return false;
  char line[kCandumpMaxLineLength + 1];
  const std::size_t length = format_candump_line(record, std::span<char>(line, kCandumpMaxLineLength));
  if (length == 0) return false;
  line[length] = '\n';
  return std::fwrite(line, 1, length + 1, file_) == length + 1;
}

bool CandumpWriter::flush() noexcept { return file_ != nullptr && std::fflush(file_) == 0; }

void CandumpWriter::close() noexcept {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

CandumpReader::~CandumpReader() {
  if (file_ != nullptr) std::fclose(file_);
}

bool CandumpReader::open(const std::string& path, std::string& error) {
  if (file_ != nullptr) std::fclose(file_);
  line_number_ = 0;
  file_ = std::fopen(path.c_str(), "r");
  if (file_ == nullptr) {
    error = "candump log " + path + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

CandumpReader::Next CandumpReader::next(CandumpRecord& out) noexcept {
  if (file_ == nullptr) return Next::kIoError;
  for (;;) {
    if (std::fgets(line_, sizeof(line_), file_) == nullptr) return std::ferror(file_) ? Next::kIoError : Next::kEnd;
    ++line_number_;
    std::size_t length = std::strlen(line_);
    if (length > 0 && line_[length - 1] == '\n') {
      --length;
    } else if (!std::feof(file_)) {
      // Longer than the buffer: skip the rest of the line and report it.
      int c = 0;
      while ((c = std::fgetc(file_)) != EOF && c != '\n') {
      }
      status_ = CandumpParseStatus::kLineTooLong;
      return Next::kBadLine;
    }
    status_ = parse_candump_line(std::string_view(line_, length), out);
    if (status_ == CandumpParseStatus::kBlank) continue;
    return status_ == CandumpParseStatus::kOk ? Next::kRecord : Next::kBadLine;
  }
}

}  // namespace hitch::can
