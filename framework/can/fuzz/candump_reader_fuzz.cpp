// libFuzzer target: any bytes through the candump line parser; whatever parses must format
// back to a line that parses to the same record.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "framework/can/candump_log.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hitch::can;
  std::string_view text(reinterpret_cast<const char*>(data), size);
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    CandumpRecord record;
    if (parse_candump_line(line, record) == CandumpParseStatus::kOk) {
      char formatted[kCandumpMaxLineLength];
      const std::size_t length = format_candump_line(record, formatted);
      if (length == 0) std::abort();
      CandumpRecord again;
      if (parse_candump_line(std::string_view(formatted, length), again) != CandumpParseStatus::kOk) std::abort();
      if (std::memcmp(&again.frame, &record.frame, sizeof(can_frame)) != 0 ||
          again.timestamp_s != record.timestamp_s || again.timestamp_us != record.timestamp_us ||
          std::strcmp(again.interface_name, record.interface_name) != 0) {
        std::abort();
      }
    }
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return 0;
}
