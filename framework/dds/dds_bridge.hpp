#pragma once
// The bridge between a real-time thread and DDS. The real-time side only pushes samples into,
// or pops samples from, bounded SPSC queues (no lock, no allocation); a push also posts a
// semaphore (an atomic increment, and a futex wake only when the writer thread sleeps on it).
// Two threads owned by the bridge do the DDS work: the writer thread writes what was pushed
// and asserts liveliness, the reader thread waits on the readers and queues what arrived.
// Endpoints are added before start(); the threads stop in stop() or the destructor.
#include <semaphore.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "framework/dds/participant.hpp"
#include "framework/dds/topics.hpp"
#include "framework/runtime/spsc_queue.hpp"

namespace hitch::dds {

struct EndpointCounts {
  std::atomic<std::uint64_t> queued{0};        // samples that entered the queue
  std::atomic<std::uint64_t> queue_full{0};    // samples refused because the queue was full
  std::atomic<std::uint64_t> transferred{0};   // written to DDS / taken from DDS
  std::atomic<std::uint64_t> dds_errors{0};    // dds_write or dds_take failed
};

class BridgeEndpoint {
 public:
  virtual ~BridgeEndpoint() = default;
  // Bridge thread only: moves samples between the queue and DDS.
  virtual void service() noexcept = 0;
  virtual dds_entity_t entity() const noexcept = 0;
  const EndpointCounts& counts() const noexcept { return counts_; }

 protected:
  EndpointCounts counts_;
};

template <typename T>
class BridgePublisher final : public BridgeEndpoint {
 public:
  BridgePublisher(dds_entity_t writer, std::size_t capacity, sem_t* wake) : writer_(writer), queue_(capacity), wake_(wake) {}
  // Real-time side. False when the queue is full (counted; the sample is not sent).
  bool publish(const T& sample) noexcept {
    if (!queue_.try_push(sample)) {
      counts_.queue_full.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    counts_.queued.fetch_add(1, std::memory_order_relaxed);
    sem_post(wake_);
    return true;
  }
  void service() noexcept override {
    while (queue_.try_pop(scratch_)) {
      if (dds_write(writer_, &scratch_) == DDS_RETCODE_OK) {
        counts_.transferred.fetch_add(1, std::memory_order_relaxed);
      } else {
        counts_.dds_errors.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }
  dds_entity_t entity() const noexcept override { return writer_; }

 private:
  dds_entity_t writer_;
  rt::SpscQueue<T> queue_;
  sem_t* wake_;
  T scratch_{};
};

template <typename T>
class BridgeSubscriber final : public BridgeEndpoint {
 public:
  BridgeSubscriber(dds_entity_t reader, std::size_t capacity) : reader_(reader), queue_(capacity) {}
  // Real-time side: the oldest received sample not yet taken.
  bool try_take(T& out) noexcept { return queue_.try_pop(out); }
  void service() noexcept override {
    for (;;) {
      void* samples[1] = {&scratch_};
      dds_sample_info_t info{};
      const dds_return_t taken = dds_take(reader_, samples, &info, 1, 1);
      if (taken < 0) {
        counts_.dds_errors.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      if (taken == 0) return;
      if (!info.valid_data) continue;  // an instance state change, not a sample
      counts_.transferred.fetch_add(1, std::memory_order_relaxed);
      if (queue_.try_push(scratch_)) {
        counts_.queued.fetch_add(1, std::memory_order_relaxed);
      } else {
        counts_.queue_full.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }
  dds_entity_t entity() const noexcept override { return reader_; }

 private:
  dds_entity_t reader_;
  rt::SpscQueue<T> queue_;
  T scratch_{};
};

class DdsBridge {
 public:
  // poll_period: how often the writer thread looks at the heartbeat when nothing is pushed.
  // Pushed and received samples wake their thread at once.
  DdsBridge(Participant& participant, std::chrono::microseconds poll_period);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  template <typename T>
  BridgePublisher<T>* add_publisher(const std::string& topic_name, const QosProfile& qos, std::size_t capacity,
                                    std::string& error) {
    if (refuse_after_start(error)) return nullptr;
    const dds_entity_t topic = participant_.topic(TopicType<T>::descriptor(), topic_name, error);
    if (topic < 0) return nullptr;
    const dds_entity_t writer = participant_.writer(topic, qos, error);
    if (writer < 0) return nullptr;
    auto endpoint = std::make_unique<BridgePublisher<T>>(writer, capacity, &wake_writer_);
    BridgePublisher<T>* raw = endpoint.get();
    publishers_.push_back(std::move(endpoint));
    return raw;
  }

  template <typename T>
  BridgeSubscriber<T>* add_subscriber(const std::string& topic_name, const QosProfile& qos, std::size_t capacity,
                                      std::string& error) {
    if (refuse_after_start(error)) return nullptr;
    const dds_entity_t topic = participant_.topic(TopicType<T>::descriptor(), topic_name, error);
    if (topic < 0) return nullptr;
    const dds_entity_t reader = participant_.reader(topic, qos, error);
    if (reader < 0) return nullptr;
    auto endpoint = std::make_unique<BridgeSubscriber<T>>(reader, capacity);
    BridgeSubscriber<T>* raw = endpoint.get();
    if (!watch_reader(reader, error)) return nullptr;
    subscribers_.push_back(std::move(endpoint));
    return raw;
  }

  bool start(std::string& error);
  void stop() noexcept;
  // After start(): runs both bridge threads under SCHED_FIFO at `priority` (1..99), meant to be
  // below the control thread's so a sample waits for the cycle, never the cycle for DDS.
  // Returns a warning per thread where the system refused (no CAP_SYS_NICE, rtprio limit).
  std::vector<std::string> set_fifo_priority(int priority);
  bool started() const noexcept { return writer_thread_.joinable(); }

  // Real-time side: one completed step. With MANUAL_BY_PARTICIPANT liveliness the bridge
  // asserts the participant's liveliness only while this keeps advancing, so a hung
  // real-time thread loses liveliness although the bridge thread still runs.
  void heartbeat() noexcept { heartbeat_.fetch_add(1, std::memory_order_relaxed); }
  std::uint64_t loops() const noexcept { return loops_.load(std::memory_order_relaxed); }

 private:
  bool refuse_after_start(std::string& error) const {
    if (started()) error = "DDS bridge: endpoints must be added before start()";
    return started();
  }
  bool watch_reader(dds_entity_t reader, std::string& error);
  void run_writer() noexcept;
  void run_reader() noexcept;

  Participant& participant_;
  std::chrono::microseconds poll_period_;
  dds_entity_t waitset_;
  dds_entity_t wake_reader_;
  sem_t wake_writer_;
  std::vector<std::unique_ptr<BridgeEndpoint>> publishers_;
  std::vector<std::unique_ptr<BridgeEndpoint>> subscribers_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> heartbeat_{0};
  std::atomic<std::uint64_t> loops_{0};
  std::thread writer_thread_;
  std::thread reader_thread_;
};

}  // namespace hitch::dds
