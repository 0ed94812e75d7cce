#include "framework/runtime/event_log.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace hitch::rt {

EventLog::EventLog(std::vector<std::string> component_names, std::size_t capacity, Sink sink)
    : names_(std::move(component_names)), queue_(capacity), sink_(std::move(sink)), thread_([this] { drain(); }) {}

EventLog::~EventLog() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void EventLog::post(const Event& event) noexcept {
  if (queue_.try_push(event)) {
    posted_.fetch_add(1, std::memory_order_release);
  } else {
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
}

std::string EventLog::format(const Event& event) const {
  char line[256];
  const std::string& component = event.component < names_.size() ? names_[event.component] : "?";
  std::snprintf(line, sizeof(line), "t=%.6f tick=%llu %s component=%s%s measured_ms=%.3f%s",
                static_cast<double>(event.time_ns) * 1e-9, static_cast<unsigned long long>(event.tick),
                std::string(to_string(event.kind)).c_str(), component.c_str(),
                event.input != kNoPort ? (" input=" + std::to_string(event.input)).c_str() : "",
                static_cast<double>(event.measured_ns) * 1e-6, event.cooperative ? " cooperative" : "");
  return line;
}

void EventLog::flush() {
  while (written_.load(std::memory_order_acquire) < posted_.load(std::memory_order_acquire)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void EventLog::drain() {
  Event event;
  for (;;) {
    bool any = false;
    while (queue_.try_pop(event)) {
      any = true;
      if (sink_) sink_(format(event));
      written_.fetch_add(1, std::memory_order_release);
    }
    if (!any) {
      if (stop_.load(std::memory_order_acquire) && queue_.empty()) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

EventLog::Sink EventLog::file_sink(const std::string& path) {
  auto file = std::make_shared<std::ofstream>(path, std::ios::app);
  if (!*file) throw std::runtime_error("cannot open event log " + path);
  return [file](const std::string& line) { *file << line << '\n' << std::flush; };
}

}  // namespace hitch::rt
