#pragma once
// Writes events to a sink off the real-time path: the cyclic thread posts into a lock-free
// queue, a logging thread drains it and formats one line per event. A full queue drops the
// event and counts it; the count is part of the runtime's statistics (no silent loss).
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "framework/runtime/event.hpp"
#include "framework/runtime/spsc_queue.hpp"

namespace hitch::rt {

class EventLog {
 public:
  using Sink = std::function<void(const std::string& line)>;
  EventLog(std::vector<std::string> component_names, std::size_t capacity, Sink sink);
  ~EventLog();  // drains what is queued, then stops
  EventLog(const EventLog&) = delete;
  EventLog& operator=(const EventLog&) = delete;

  void post(const Event& event) noexcept;
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  std::string format(const Event& event) const;
  void flush();  // blocks until the queue is empty (not for the cyclic thread)

  static Sink file_sink(const std::string& path);  // appends lines; throws if it cannot open

 private:
  void drain();
  std::vector<std::string> names_;
  SpscQueue<Event> queue_;
  Sink sink_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> posted_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace hitch::rt
