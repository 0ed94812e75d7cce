#include "framework/dds/dds_bridge.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <cstring>

namespace hitch::dds {

DdsBridge::DdsBridge(Participant& participant, std::chrono::microseconds poll_period)
    : participant_(participant), poll_period_(poll_period),
      waitset_(dds_create_waitset(participant.handle())),
      wake_reader_(dds_create_guardcondition(participant.handle())) {
  sem_init(&wake_writer_, 0, 0);
  if (waitset_ > 0 && wake_reader_ > 0) dds_waitset_attach(waitset_, wake_reader_, wake_reader_);
}

DdsBridge::~DdsBridge() {
  stop();
  publishers_.clear();
  subscribers_.clear();
  if (waitset_ > 0) dds_delete(waitset_);
  if (wake_reader_ > 0) dds_delete(wake_reader_);
  sem_destroy(&wake_writer_);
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
  if (waitset_ <= 0 || wake_reader_ <= 0) {
    error = dds_error("DDS bridge: waitset", waitset_ <= 0 ? waitset_ : wake_reader_);
    return false;
  }
  if (started()) {
    error = "DDS bridge: already started";
    return false;
  }
  running_.store(true, std::memory_order_release);
  writer_thread_ = std::thread([this] { run_writer(); });
  reader_thread_ = std::thread([this] { run_reader(); });
  return true;
}

std::vector<std::string> DdsBridge::set_fifo_priority(int priority) {
  std::vector<std::string> warnings;
  if (!started()) {
    warnings.push_back("DDS bridge: set_fifo_priority before start()");
    return warnings;
  }
  sched_param param{};
  param.sched_priority = priority;
  std::thread* threads[] = {&writer_thread_, &reader_thread_};
  const char* names[] = {"writer", "reader"};
  for (int i = 0; i < 2; ++i) {
    const int rc = pthread_setschedparam(threads[i]->native_handle(), SCHED_FIFO, &param);
    if (rc != 0) {
      warnings.push_back(std::string("DDS bridge ") + names[i] + " thread: SCHED_FIFO " + std::to_string(priority) +
                         " refused (" + std::strerror(rc) + "); it runs at normal priority");
    }
  }
  return warnings;
}

void DdsBridge::stop() noexcept {
  if (!writer_thread_.joinable()) return;
  running_.store(false, std::memory_order_release);
  sem_post(&wake_writer_);
  dds_set_guardcondition(wake_reader_, true);
  writer_thread_.join();
  reader_thread_.join();
  dds_set_guardcondition(wake_reader_, false);
}

void DdsBridge::run_writer() noexcept {
  std::uint64_t asserted_heartbeat = 0;
  while (running_.load(std::memory_order_acquire)) {
    timespec until{};
    clock_gettime(CLOCK_REALTIME, &until);  // sem_timedwait takes CLOCK_REALTIME
    const long long until_ns = until.tv_nsec + static_cast<long long>(poll_period_.count()) * 1000;
    until.tv_sec += static_cast<time_t>(until_ns / 1000000000);
    until.tv_nsec = static_cast<long>(until_ns % 1000000000);
    sem_timedwait(&wake_writer_, &until);
    for (const auto& endpoint : publishers_) endpoint->service();
    const std::uint64_t heartbeat = heartbeat_.load(std::memory_order_relaxed);
    if (heartbeat != asserted_heartbeat) {
      asserted_heartbeat = heartbeat;
      participant_.assert_liveliness();
    }
    loops_.fetch_add(1, std::memory_order_relaxed);
  }
  for (const auto& endpoint : publishers_) endpoint->service();  // flush what was pushed last
}

void DdsBridge::run_reader() noexcept {
  const dds_duration_t timeout = DDS_MSECS(100);  // data and stop() wake it; this is a backstop
  while (running_.load(std::memory_order_acquire)) {
    dds_waitset_wait(waitset_, nullptr, 0, timeout);
    for (const auto& endpoint : subscribers_) endpoint->service();
  }
}

}  // namespace hitch::dds
