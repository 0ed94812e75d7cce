#pragma once
// A CAN bus inside one process, with no threads and no wall clock: the HIL's lockstep mode
// sets the bus time, nodes send and receive through endpoints, and every frame reaches every
// other endpoint at (send time + injected delay). Same seed, same sends, same deliveries.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "framework/can/can_fault_injector.hpp"
#include "framework/can/emulated_bus_off.hpp"
#include "framework/can/can_transport.hpp"

namespace hitch::can {

struct InProcessCanBusConfig {
  std::size_t endpoints = 8;
  std::size_t queue_capacity = 64;  // frames waiting per endpoint; beyond, an rx overflow
  std::uint64_t seed = 0;
  EmulatedBusOffConfig bus_off{};   // each endpoint's controller: bit rate, restart-ms
};

struct InProcessCanBusCounts {
  std::uint64_t frames_sent = 0;
  std::uint64_t refused_bus_off = 0;  // sends refused because the sender was bus-off
  std::uint64_t rx_overflows = 0;     // frames lost to a full endpoint queue (reported to it)
};

class InProcessCanBus {
 public:
  explicit InProcessCanBus(const InProcessCanBusConfig& config);

  CanTransport& endpoint(std::size_t index) { return endpoints_.at(index); }
  std::size_t endpoint_count() const noexcept { return endpoints_.size(); }

  void set_time_ns(std::int64_t now_ns) noexcept { now_ns_ = now_ns; }
  std::int64_t time_ns() const noexcept { return now_ns_; }

  CanFaultInjector& faults() noexcept { return faults_; }
  const InProcessCanBusCounts& counts() const noexcept { return counts_; }

  // The endpoint's transmissions fail from now for duration_ns: its controller goes bus-off
  // and recovers as a real one does (emulated_bus_off.hpp), each state change an error frame
  // it receives; while off the bus it neither sends nor receives. False for an unknown
  // endpoint or a negative duration.
  bool inject_bus_off(std::size_t index, std::int64_t duration_ns) noexcept;
  const EmulatedBusOff& controller(std::size_t index) const { return endpoints_.at(index).controller_; }

 private:
  struct Slot {
    can_frame frame{};
    std::int64_t deliver_at_ns = 0;
    std::uint64_t sequence = 0;
    bool used = false;
  };

  class Endpoint final : public CanTransport {
   public:
    Endpoint(InProcessCanBus& bus, std::size_t index, std::size_t capacity, const EmulatedBusOffConfig& bus_off);
    Endpoint(Endpoint&& other) noexcept;
    CanIoStatus send(const can_frame& frame) noexcept override;
    CanIoStatus receive(CanReceived& out) noexcept override;
    CanBusState bus_state() const noexcept override { return state_; }

   private:
    friend class InProcessCanBus;
    bool enqueue(const can_frame& frame, std::int64_t deliver_at_ns, std::uint64_t sequence) noexcept;
    CanIoStatus report(const can_frame& error_frame, std::int64_t at_ns, CanReceived& out) noexcept;

    InProcessCanBus* bus_;
    std::size_t index_;
    std::vector<Slot> slots_;
    CanBusState state_ = CanBusState::kErrorActive;
    bool overflow_report_pending_ = false;
    EmulatedBusOff controller_;
  };

  void broadcast(std::size_t sender, const can_frame& frame) noexcept;

  std::vector<Endpoint> endpoints_;
  CanFaultInjector faults_;
  InProcessCanBusCounts counts_{};
  std::int64_t now_ns_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace hitch::can
