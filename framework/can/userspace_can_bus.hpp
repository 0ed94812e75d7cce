#pragma once
// A CAN bus between processes: a broker owns a Unix SOCK_SEQPACKET socket, each node connects
// as a client, and every frame a client sends reaches every other client (CAN is a broadcast
// medium), stamped with the broker's time. The broker applies the fault rules (drop, delay,
// corrupt) and emulates a node's bus-off and its ISO 11898 recovery (emulated_bus_off.hpp),
// sending the node the same error frames a SocketCAN controller would. Time is passed in, so a HIL can drive the broker from a simulated clock.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/can/can_fault_injector.hpp"
#include "framework/can/can_transport.hpp"
#include "framework/can/emulated_bus_off.hpp"

namespace hitch::can {

// One packet on the broker's socket, in both directions.
struct CanWirePacket {
  static constexpr std::uint32_t kHello = 0x48434831;  // "HCH1": first packet, names the node
  static constexpr std::uint32_t kFrame = 0x48434346;  // "HCCF": one can_frame
  std::uint32_t kind = kFrame;
  std::uint32_t reserved = 0;
  std::int64_t timestamp_ns = 0;
  can_frame frame{};
  char node_name[32]{};
};

struct CanBrokerConfig {
  std::string socket_path;
  std::size_t max_clients = 16;
  std::size_t delay_capacity = 256;  // frames held back by the delay fault
  std::uint64_t seed = 0;
  EmulatedBusOffConfig bus_off{};    // every node's controller: bit rate, restart-ms
};

struct CanBrokerCounts {
  std::uint64_t forwarded = 0;           // frames accepted from a client and sent on
  std::uint64_t refused_bus_off = 0;     // frames from a node that is bus-off
  std::uint64_t malformed_packets = 0;   // wrong size, kind or frame: the client is dropped
  std::uint64_t client_overflows = 0;    // a client's socket was full: reported to it
  std::uint64_t delay_buffer_full = 0;   // a delayed frame sent at once instead
  std::uint64_t rejected_clients = 0;    // connections beyond max_clients
};

struct CanBrokerOpenResult {
  std::unique_ptr<class CanBroker> broker;
  std::string error;
};

class CanBroker {
 public:
  static CanBrokerOpenResult open(const CanBrokerConfig& config);
  ~CanBroker();
  CanBroker(const CanBroker&) = delete;
  CanBroker& operator=(const CanBroker&) = delete;

  // Waits up to timeout_ms for a connection or a packet (0: do not wait).
  void wait(int timeout_ms) noexcept;
  // Accepts connections, forwards every pending packet, releases due delayed frames and
  // pending error frames. Never blocks.
  void service(std::int64_t now_ns) noexcept;

  // The named node goes bus-off now for duration_ns (see InProcessCanBus::inject_bus_off).
  // False if no connected node has that name.
  bool inject_bus_off(std::string_view node_name, std::int64_t now_ns, std::int64_t duration_ns) noexcept;

  CanFaultInjector& faults() noexcept { return faults_; }
  const CanBrokerCounts& counts() const noexcept { return counts_; }
  std::size_t connected_clients() const noexcept;
  bool has_client(std::string_view node_name) const noexcept;

 private:
  struct Client {
    int fd = -1;
    char name[32]{};
    bool named = false;
    bool overflow_report_pending = false;
    EmulatedBusOff controller;
  };
  struct Delayed {
    can_frame frame{};
    std::size_t sender = 0;
    std::int64_t release_at_ns = 0;
    std::uint64_t sequence = 0;
    bool used = false;
  };

  explicit CanBroker(const CanBrokerConfig& config, int listen_fd);
  void accept_clients() noexcept;
  void read_client(std::size_t index, std::int64_t now_ns) noexcept;
  void forward(std::size_t sender, const can_frame& frame, std::int64_t now_ns) noexcept;
  void send_to(std::size_t index, const can_frame& frame, std::int64_t now_ns) noexcept;
  void send_error_reports(std::int64_t now_ns) noexcept;
  void release_delayed(std::int64_t now_ns) noexcept;
  void close_client(std::size_t index) noexcept;
  bool is_bus_off(Client& client, std::int64_t now_ns) noexcept;

  std::string socket_path_;
  int listen_fd_;
  std::vector<Client> clients_;
  std::vector<Delayed> delayed_;
  CanFaultInjector faults_;
  EmulatedBusOffConfig bus_off_config_;
  CanBrokerCounts counts_{};
  std::uint64_t sequence_ = 0;
};

struct UserspaceCanOpenResult {
  std::unique_ptr<class UserspaceCanClient> client;
  std::string error;
};

class UserspaceCanClient final : public CanTransport {
 public:
  // Connects to a broker and names this node (up to 31 characters).
  static UserspaceCanOpenResult connect(const std::string& socket_path, std::string_view node_name);
  ~UserspaceCanClient() override;

  CanIoStatus send(const can_frame& frame) noexcept override;
  CanIoStatus receive(CanReceived& out) noexcept override;
  CanBusState bus_state() const noexcept override { return state_; }

  // Waits up to timeout_ms until a packet can be received; true if one can.
  bool wait_readable(int timeout_ms) noexcept;
  int fd() const noexcept { return fd_; }
  int last_errno() const noexcept { return last_errno_; }

 private:
  explicit UserspaceCanClient(int fd) noexcept : fd_(fd) {}
  int fd_;
  int last_errno_ = 0;
  CanBusState state_ = CanBusState::kErrorActive;
};

}  // namespace hitch::can
