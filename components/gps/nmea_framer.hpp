#pragma once
// Cuts a serial byte stream into NMEA lines. Bytes arrive in chunks of any size; a line starts
// at '$' (or '!', the encapsulation delimiter of AIS and others) and ends at '\n' or '\r'
// (either alone, so a receiver that omits '\r' is read too). Bytes outside a line are counted
// as garbage; a start delimiter inside a line means the previous one was cut short, except a
// second one right after the first ("$$GNRMC", which some receivers send: the parser reads it
// and warns); a line longer than kMaxSentenceChars is dropped whole and reported once.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "components/gps/nmea_types.hpp"

namespace hitch::gps {

enum class FramedLineKind : std::uint8_t {
  kComplete,     // text is the line without its terminator
  kInterrupted,  // a new '$' arrived first; text is the partial line (a truncated sentence)
  kOverlong,     // longer than kMaxSentenceChars; text is empty
};

struct FramedLine {
  FramedLineKind kind = FramedLineKind::kComplete;
  std::string_view text;  // valid only inside the callback
};

class NmeaFramer {
 public:
  // Calls on_line(const FramedLine&) for each line ended in this chunk, in order.
  template <typename OnLine>
  void feed(std::span<const std::uint8_t> bytes, OnLine&& on_line) noexcept {
    for (const std::uint8_t byte : bytes) {
      if (byte == '$' || byte == '!') {
        if (in_line_ && length_ == 1 && static_cast<std::uint8_t>(buffer_[0]) == byte) {
          append(byte);
          continue;
        }
        emit_pending_as(FramedLineKind::kInterrupted, on_line);
        in_line_ = true;
        length_ = 0;
        overlong_ = false;
        append(byte);
      } else if (byte == '\n' || byte == '\r') {
        emit_pending_as(FramedLineKind::kComplete, on_line);
      } else if (in_line_) {
        append(byte);
      } else {
        ++garbage_bytes_;
      }
    }
  }

  // Drops a partial line (on disconnect); true if there was one, to be counted as truncated.
  bool abandon_partial_line() noexcept;

  std::uint64_t garbage_bytes() const noexcept { return garbage_bytes_; }

 private:
  void append(std::uint8_t byte) noexcept {
    if (length_ == buffer_.size()) {
      overlong_ = true;
      return;
    }
    buffer_[length_++] = static_cast<char>(byte);
  }

  template <typename OnLine>
  void emit_pending_as(FramedLineKind kind, OnLine& on_line) noexcept {
    if (!in_line_) return;
    in_line_ = false;
    if (overlong_) {
      on_line(FramedLine{FramedLineKind::kOverlong, {}});
    } else {
      on_line(FramedLine{kind, std::string_view(buffer_.data(), length_)});
    }
    length_ = 0;
    overlong_ = false;
  }

  // One more than the longest accepted sentence, so an overlong line is recognised as such.
  std::array<char, kMaxSentenceChars + 1> buffer_{};
  std::size_t length_ = 0;
  bool in_line_ = false;
  bool overlong_ = false;
  std::uint64_t garbage_bytes_ = 0;
};

}  // namespace hitch::gps
