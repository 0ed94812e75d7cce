// CAN driver benchmarks: what the receive path does for every frame, and the candump log
// format. BM_CanDecodeFrame is the full check of one frame by the receivers of hitch.dbc: id
// lookup, DLC, CRC-8 checksum, alive counter, every signal decoded and range-checked, the
// latest value stored.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <string>

#include "components/can_bus/can_receiver.hpp"
#include "contracts/dbc/dbc_parser.hpp"
#include "contracts/dbc/signal_codec.hpp"
#include "framework/can/candump_log.hpp"

namespace {

const hitch::can_bus::CanDatabase& hitch_database() {
  static const hitch::can_bus::CanDatabase db = [] {
    hitch::can_bus::CanDatabase loaded;
    std::string error;
    if (!hitch::can_bus::load_dbc_file(std::string(HITCH_SOURCE_DIR) + "/schemas/hitch.dbc", loaded, error)) std::abort();
    return loaded;
  }();
  return db;
}

// Sixteen consecutive frames of a message, so the alive counter advances as on the bus.
std::array<can_frame, 16> frames_of(std::string_view message_name, std::array<double, 6> values) {
  const hitch::can_bus::MessageDef& message = *hitch_database().find(message_name);
  std::array<can_frame, 16> frames{};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto status = hitch::can_bus::encode_message(
        message, std::span<const double>(values.data(), message.signals.size()), static_cast<std::uint8_t>(i), frames[i]);
    if (status != hitch::can_bus::EncodeStatus::kOk) std::abort();
  }
  return frames;
}

void run_receivers(benchmark::State& state, const std::array<can_frame, 16>& frames) {
  hitch::can_bus::CanReceiverSet receivers;
  receivers.configure(hitch_database(), 100'000'000);
  std::int64_t now_ns = 0;
  std::size_t next = 0;
  for (auto _ : state) {
    now_ns += 20'000'000;
    const hitch::can_bus::FrameCheck check = receivers.on_frame(frames[next], now_ns);
    benchmark::DoNotOptimize(check);
    next = (next + 1) & 15u;
  }
  if (receivers.receivers().empty() || receivers.find(frames[0].can_id)->faults().faults() != 0) {
    state.SkipWithError("frames were not accepted");
  }
}

void BM_CanDecodeFrame(benchmark::State& state) {
  // The hitch-angle sensor's frame: 4 signals, Intel.
  run_receivers(state, frames_of("HitchAngle", {0, 0, 1, 0.1234, 0, 0}));
}
BENCHMARK(BM_CanDecodeFrame);

void BM_CanDecodeWheelEncoders(benchmark::State& state) {
  // 8 bytes, 6 signals, three of them Motorola.
  run_receivers(state, frames_of("WheelEncoders", {0, 0, 1, 1.503, 1.497, 1.5}));
}
BENCHMARK(BM_CanDecodeWheelEncoders);

void BM_CanEncodeFrame(benchmark::State& state) {
  const hitch::can_bus::MessageDef& message = *hitch_database().find(std::string_view("TractorSteerCmd"));
  const std::array<double, 4> values{0, 0, 1, -0.2345};
  can_frame frame{};
  std::uint8_t counter = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(hitch::can_bus::encode_message(message, values, counter++, frame));
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_CanEncodeFrame);

void BM_CandumpParseLine(benchmark::State& state) {
  hitch::can::CandumpRecord record;
  for (auto _ : state) {
    std::string_view line = "(1700000000.123456) can0 130#11223344556677AA";
    benchmark::DoNotOptimize(line);
    benchmark::DoNotOptimize(hitch::can::parse_candump_line(line, record));
    benchmark::DoNotOptimize(record);
  }
}
BENCHMARK(BM_CandumpParseLine);

}  // namespace
