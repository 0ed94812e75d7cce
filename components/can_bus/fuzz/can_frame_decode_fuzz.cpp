// libFuzzer target: arbitrary frames (id, dlc, payload, time step from the input bytes)
// through hitch's own database and its receivers. Every frame is either accepted or counted
// under exactly one fault.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "components/can_bus/can_receiver.hpp"
#include "contracts/dbc/dbc_parser.hpp"

namespace {

const hitch::can_bus::CanDatabase& database() {
  static const hitch::can_bus::CanDatabase db = [] {
    hitch::can_bus::CanDatabase loaded;
    std::string error;
    if (!hitch::can_bus::load_dbc_file(HITCH_DBC_PATH, loaded, error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      std::abort();
    }
    return loaded;
  }();
  return db;
}

std::uint64_t total(const hitch::can_bus::CanReceiverSet& set) {
  std::uint64_t sum = set.counts().unknown_id + set.counts().not_standard;
  for (const auto& receiver : set.receivers()) {
    const auto& f = receiver.faults();
    sum += f.accepted + f.bad_dlc + f.bad_checksum + f.counter_repeat + f.out_of_range;
  }
  return sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hitch::can_bus::CanReceiverSet receivers;
  receivers.configure(database(), 100'000'000);
  std::int64_t now_ns = 0;
  std::uint64_t frames = 0;
  // Each record: 2 bytes id (little-endian, all 16 bits kept so extended/odd ids occur),
  // 1 byte dlc, 1 byte time step in ms, 8 bytes payload.
  constexpr std::size_t kRecord = 12;
  for (std::size_t at = 0; at + kRecord <= size; at += kRecord) {
    can_frame frame{};
    const std::uint32_t raw_id = static_cast<std::uint32_t>(data[at] | (data[at + 1] << 8));
    frame.can_id = (raw_id & 0x7FF) | ((raw_id & 0x8000) != 0 ? CAN_EFF_FLAG : 0u);
    frame.len = data[at + 2];
    now_ns += std::int64_t{data[at + 3]} * 1'000'000;
    std::memcpy(frame.data, data + at + 4, 8);
    receivers.on_frame(frame, now_ns);
    receivers.check_timeouts(now_ns);
    ++frames;
  }
  if (total(receivers) != frames) std::abort();
  return 0;
}
