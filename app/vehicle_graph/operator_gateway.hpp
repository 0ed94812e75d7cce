#pragma once
// Operator commands for the vehicle graph. Checking a command (with DDS Security, its writer's
// certificate first, framework/dds/writer_identity.hpp; then HMAC-SHA256, sequence, age, range:
// components/operator/command_auth.hpp) may allocate and takes OpenSSL, so it runs on
// the gateway's own thread, never the real-time one: the thread waits on the DDS reader,
// verifies, answers every command with a verdict Event naming the writer's certificate
// subject when there is one ("command stop #N from alice (CN=alice,OU=operator,O=tractor-7)
// accepted" / "refused: bad_tag"), as the supervisor process does, so `hitch command` reads
// it, and queues what each accepted command asks of the supervisor (operator_request.hpp) for the
// operator_commands component (lock-free, bounded). A command that verifies but cannot be
// applied (a mode the operator may not choose, a full queue) is refused with that reason.
//
// Bindings of the deployment's dds section: subscribe `graph.operator_command`, publish
// `graph.events` (the verdicts go on the events topic, from this thread's own writer).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "components/operator/command_auth.hpp"
#include "supervisor/supervisor_inputs.hpp"
#include "framework/dds/dds_settings.hpp"
#include "framework/dds/participant.hpp"
#include "framework/runtime/component.hpp"
#include "framework/runtime/registry.hpp"
#include "framework/runtime/spsc_queue.hpp"

namespace hitch::vehicle_graph {

struct GatewayCounts {
  std::atomic<std::uint64_t> accepted{0};
  std::atomic<std::uint64_t> refused{0};
  std::atomic<std::uint64_t> queue_full{0};
};

class OperatorGateway {
 public:
  // key: null refuses every command ("no key_file configured"). Null with error on failure.
  static std::unique_ptr<OperatorGateway> open(dds::Participant& participant, const dds::DdsSettings& settings,
                                               std::optional<operator_io::CommandKey> key,
                                               operator_io::CommandPolicy policy, std::string& error);
  ~OperatorGateway();
  OperatorGateway(const OperatorGateway&) = delete;
  OperatorGateway& operator=(const OperatorGateway&) = delete;

  void start();
  void stop() noexcept;

  // Real-time side: the oldest accepted request not yet taken.
  bool try_take(supervisor::OperatorInput& out) noexcept { return accepted_.try_pop(out); }
  const GatewayCounts& counts() const noexcept { return counts_; }

 private:
  OperatorGateway() = default;
  void run() noexcept;
  void handle(hitch_msg_OperatorCommand& command, dds_instance_handle_t publication);

  dds::Participant* participant_ = nullptr;
  dds_entity_t reader_ = 0;
  dds_entity_t event_writer_ = 0;
  dds_entity_t waitset_ = 0;
  dds_entity_t wake_ = 0;
  std::optional<operator_io::CommandVerifier> verifier_;
  rt::SpscQueue<supervisor::OperatorInput> accepted_{32};
  GatewayCounts counts_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};

// operator_commands (every tick): takes the gateway's accepted requests; output `request`
// (supervisor::OperatorInput) carries those taken in one tick, merged (merge_request), to
// vehicle_supervisor's input `operator_request`, which gives them to the supervisor's next step.
void register_operator_component(rt::ComponentRegistry& registry, OperatorGateway& gateway);

}  // namespace hitch::vehicle_graph
