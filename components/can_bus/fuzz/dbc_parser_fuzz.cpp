// libFuzzer target: any text through the DBC parser; whatever it accepts must decode and
// encode a frame of every message without touching memory outside the frame.
#include <linux/can.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "components/can_bus/can_receiver.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hitch::can_bus;
  CanDatabase db;
  const DbcParseResult result = parse_dbc(std::string_view(reinterpret_cast<const char*>(data), size), db);
  if (!result.ok) {
    if (result.line == 0 || result.message.empty()) std::abort();  // refusals must say where and why
    return 0;
  }
  CanReceiverSet receivers;
  receivers.configure(db, 100'000'000);
  for (const MessageDef& message : db.messages) {
    if (db.find(message.id) != &message) std::abort();
    can_frame frame{};
    frame.can_id = message.id;
    frame.len = message.dlc;
    for (std::size_t i = 0; i < 8 && i < size; ++i) frame.data[i] = data[i];
    std::vector<double> values(message.signals.size());
    decode_signals(message, frame, values);
    receivers.on_frame(frame, 0);
    can_frame encoded{};
    (void)encode_message(message, values, 1, encoded);
  }
  return 0;
}
