#include "components/can_bus/candump_decoder.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "components/can_bus/can_receiver.hpp"
#include "framework/can/can_error_frame.hpp"

namespace hitch::can_bus {

namespace {

std::string quoted(const std::string& text) { return nlohmann::json(text).dump(); }

std::string error_flags(const hitch::can::CanErrorReport& e) {
  std::string flags;
  const auto add = [&](bool set, const char* name) {
    if (!set) return;
    if (!flags.empty()) flags += ",";
    flags += fmt::format("\"{}\"", name);
  };
  add(e.bus_off, "bus_off");
  add(e.error_passive, "error_passive");
  add(e.error_warning, "error_warning");
  add(e.back_to_error_active, "error_active");
  add(e.restarted, "restarted");
  add(e.rx_overflow, "rx_overflow");
  add(e.tx_overflow, "tx_overflow");
  add(e.controller_problem && !e.error_passive && !e.error_warning && !e.rx_overflow && !e.tx_overflow &&
          !e.back_to_error_active,
      "controller_problem");
  add(e.protocol_violation, "protocol_violation");
  add(e.transceiver_problem, "transceiver_problem");
  add(e.no_ack, "no_ack");
  add(e.lost_arbitration, "lost_arbitration");
  add(e.tx_timeout, "tx_timeout");
  add(e.bus_error, "bus_error");
  return "[" + flags + "]";
}

int decimals_of(double step) {
  int decimals = 0;
  for (double scaled = std::fabs(step); decimals < 12 && std::fabs(scaled - std::round(scaled)) > 1e-9 * std::max(1.0, scaled);
       scaled *= 10.0) {
    ++decimals;
  }
  return decimals;
}

// A physical value with the digits its scale and offset give it (0.001 -> 3 decimals), so
// 1505 * 0.001 prints as 1.505 and not as the nearest double's 17 digits.
std::string format_physical(const SignalDef& signal, double value) {
  const int decimals = std::max(decimals_of(signal.scale), decimals_of(signal.offset));
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (text == "-0" || text.find_first_not_of("-0.") == std::string::npos) text = decimals == 0 ? "0" : fmt::format("{:.{}f}", 0.0, decimals);
  return text;
}

const char* fault_name(const FrameCheck& check) {
  if (check.fault == FrameFault::kNone && check.counter == CounterVerdict::kSkip) return "counter_skip";
  return to_string(check.fault);
}

}  // namespace

CandumpDecodeSummary decode_candump_log(hitch::can::CandumpReader& reader, const CanDatabase& database,
                                        std::int64_t default_timeout_ns, std::ostream& out, std::ostream& diagnostics) {
  CandumpDecodeSummary summary;
  CanReceiverSet receivers;
  receivers.configure(database, default_timeout_ns);
  hitch::can::CandumpRecord record;
  for (;;) {
    const auto next = reader.next(record);
    if (next == hitch::can::CandumpReader::Next::kEnd) break;
    if (next == hitch::can::CandumpReader::Next::kIoError) {
      summary.read_error = true;
      break;
    }
    if (next == hitch::can::CandumpReader::Next::kBadLine) {
      ++summary.bad_lines[to_string(reader.status())];
      if (summary.first_bad_line == 0) summary.first_bad_line = reader.line_number();
      diagnostics << fmt::format("line {}: {}\n", reader.line_number(), to_string(reader.status()));
      continue;
    }
    ++summary.records;
    const std::int64_t now_ns = static_cast<std::int64_t>(record.timestamp_s) * 1'000'000'000 +
                                std::int64_t{record.timestamp_us} * 1'000;
    const can_frame& frame = record.frame;
    std::string line = fmt::format("{{\"t\":{}.{:06},\"iface\":{},", record.timestamp_s, record.timestamp_us,
                                   quoted(record.interface_name));
    if (hitch::can::is_error_frame(frame)) {
      ++summary.error_frames;
      line += fmt::format("\"id\":\"0x{:08X}\",\"verdict\":\"error_frame\",\"error\":{}}}",
                          frame.can_id & (CAN_ERR_FLAG | CAN_ERR_MASK), error_flags(hitch::can::decode_error_frame(frame)));
      out << line << '\n';
      continue;
    }
    const bool extended = (frame.can_id & CAN_EFF_FLAG) != 0;
    line += extended ? fmt::format("\"id\":\"0x{:08X}\",", frame.can_id & CAN_EFF_MASK)
                     : fmt::format("\"id\":\"0x{:03X}\",", frame.can_id & CAN_SFF_MASK);
    line += fmt::format("\"dlc\":{},", frame.len);
    receivers.check_timeouts(now_ns);
    const MessageReceiver* receiver = receivers.receiver_for(frame);
    const std::int64_t age_before_ns = receiver != nullptr ? receiver->age_ns(now_ns) : -1;
    const bool was_stale = receiver != nullptr && receiver->has_value() && receiver->is_stale(now_ns);
    const FrameCheck check = receivers.on_frame(frame, now_ns);
    if (check.accepted()) ++summary.accepted;
    if (!check.accepted() || check.counter == CounterVerdict::kSkip) ++summary.faults[fault_name(check)];
    if (receiver == nullptr) {
      line += fmt::format("\"message\":null,\"verdict\":\"{}\"}}", to_string(check.fault));
      out << line << '\n';
      continue;
    }
    const MessageDef& message = receiver->message();
    line += fmt::format("\"message\":\"{}\",\"checksum\":\"{}\",\"counter\":\"{}\",\"verdict\":\"{}\",", message.name,
                        to_string(check.checksum), to_string(check.counter),
                        check.accepted() ? "accepted" : to_string(check.fault));
    if (check.fault == FrameFault::kOutOfRange) {
      line += fmt::format("\"out_of_range\":\"{}\",", message.signals[static_cast<std::size_t>(check.out_of_range_signal)].name);
    }
    line += age_before_ns < 0 ? std::string("\"age_s\":null,") : fmt::format("\"age_s\":{},", static_cast<double>(age_before_ns) * 1e-9);
    line += fmt::format("\"stale\":{},", was_stale ? "true" : "false");
    if (check.fault == FrameFault::kBadDlc) {
      line += "\"signals\":null}";
    } else {
      line += "\"signals\":{";
      const auto values = receiver->last_decoded();
      for (std::size_t i = 0; i < message.signals.size(); ++i) {
        line += fmt::format("{}\"{}\":{}", i == 0 ? "" : ",", message.signals[i].name, format_physical(message.signals[i], values[i]));
      }
      line += "}}";
    }
    out << line << '\n';
  }
  std::uint64_t timeouts = 0;
  for (const MessageReceiver& receiver : receivers.receivers()) timeouts += receiver.faults().timeouts;
  if (timeouts > 0) summary.faults["timeout"] = timeouts;
  return summary;
}

void print_summary(const CandumpDecodeSummary& summary, std::ostream& err) {
  err << fmt::format("{} records, {} accepted, {} error frames\n", summary.records, summary.accepted, summary.error_frames);
  for (const auto& [reason, count] : summary.faults) err << fmt::format("fault {}: {}\n", reason, count);
  for (const auto& [reason, count] : summary.bad_lines) err << fmt::format("malformed lines ({}): {}\n", reason, count);
  if (summary.read_error) err << "read error: the log was not read to its end\n";
}

}  // namespace hitch::can_bus
