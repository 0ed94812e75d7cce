#pragma once
// FoxgloveServer on a loopback port with its I/O on a thread of its own (it is single-threaded:
// everything it does happens inside run_for, on that thread). Tests hand it work with `on`,
// which runs a function there between two run_for slices and waits for it.
#include <atomic>
#include <functional>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/foxglove_bridge/foxglove_server.hpp"

namespace hitch::foxglove_bridge::test {

class ServerThread {
 public:
  bool start(std::vector<ChannelAdvert> channels, std::vector<ServiceAdvert> services,
             std::function<HttpResponse(const std::string&, const std::string&)> http, std::string& error,
             WsServerOptions options = {}) {
    options.port = 0;
    if (!server_.start(options, "hitch", std::move(channels), std::move(services), std::move(http), error)) return false;
    thread_ = std::thread([this] {
      while (!stop_.load()) {
        server_.run_for(std::chrono::milliseconds(2));
        std::vector<std::function<void()>> work;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          work.swap(work_);
        }
        for (auto& w : work) w();
      }
      server_.shut_down();
    });
    return true;
  }
  ~ServerThread() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  unsigned short port() const { return server_.port(); }

  // Runs f on the server's thread and returns its result.
  template <typename F>
  auto on(F&& f) -> decltype(f(std::declval<FoxgloveServer&>())) {
    using R = decltype(f(std::declval<FoxgloveServer&>()));
    auto task = std::make_shared<std::packaged_task<R()>>([this, f = std::forward<F>(f)]() mutable { return f(server_); });
    auto result = task->get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      work_.push_back([task] { (*task)(); });
    }
    return result.get();
  }

 private:
  FoxgloveServer server_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::vector<std::function<void()>> work_;
};

}  // namespace hitch::foxglove_bridge::test
