#include "framework/dds/dds_bridge.hpp"

namespace hitch::dds {

DdsBridge::DdsBridge(Participant& participant, std::chrono::microseconds poll_period)
    : participant_(participant), poll_period_(poll_period),
      waitset_(dds_create_waitset(participant.handle())),
      wake_(dds_create_guardcondition(participant.handle())) {
  if (waitset_ > 0 && wake_ > 0) dds_waitset_attach(waitset_, wake_, wake_);
}

DdsBridge::~DdsBridge() {
  stop();
  endpoints_.clear();
  if (waitset_ > 0) dds_delete(waitset_);
  if (wake_ > 0) dds_delete(wake_);
}

bool DdsBridge::watch_reader(dds_entity_t reader, std::string& error) {
  const dds_return_t rc = dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  const dds_return_t attached = rc == DDS_RETCODE_OK ? dds_waitset_attach(waitset_, reader, reader) : rc;
  if (attached != DDS_RETCODE_OK) {
    error = dds_error("DDS bridge: watch reader", attached);
    return false;
  }
  return true;
}

bool DdsBridge::start(std::string& error) {
  if (waitset_ <= 0 || wake_ <= 0) {
    error = dds_error("DDS bridge: waitset", waitset_ <= 0 ? waitset_ : wake_);
    return false;
  }
  if (started()) {
    error = "DDS bridge: already started";
    return false;
  }
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this] { run(); });
  return true;
}

void DdsBridge::stop() noexcept {
  if (!thread_.joinable()) return;
  running_.store(false, std::memory_order_release);
  dds_set_guardcondition(wake_, true);
  thread_.join();
  dds_set_guardcondition(wake_, false);
}

void DdsBridge::run() noexcept {
  std::uint64_t asserted_heartbeat = 0;
  const dds_duration_t timeout = static_cast<dds_duration_t>(poll_period_.count()) * 1000;
  while (running_.load(std::memory_order_acquire)) {
    dds_waitset_wait(waitset_, nullptr, 0, timeout);
    for (const auto& endpoint : endpoints_) endpoint->service();
    const std::uint64_t heartbeat = heartbeat_.load(std::memory_order_relaxed);
    if (heartbeat != asserted_heartbeat) {
      asserted_heartbeat = heartbeat;
      participant_.assert_liveliness();
    }
    loops_.fetch_add(1, std::memory_order_relaxed);
  }
  for (const auto& endpoint : endpoints_) endpoint->service();  // flush what was pushed last
}

}  // namespace hitch::dds
