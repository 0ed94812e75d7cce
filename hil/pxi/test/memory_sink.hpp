#pragma once
// A ByteSink that keeps what it is given, with an optional capacity (to test lost bytes).
#include <cstddef>
#include <string>

#include "hil/pxi/byte_sink.hpp"

namespace hitch::hil::pxi::test {

class MemorySink final : public ByteSink {
 public:
  explicit MemorySink(std::size_t capacity = 1 << 20) : capacity_(capacity) { bytes.reserve(capacity); }
  std::size_t write(std::span<const char> data) noexcept override {
    const std::size_t n = std::min(data.size(), capacity_ - bytes.size());
    bytes.append(data.data(), n);
    return n;
  }
  std::string bytes;

 private:
  std::size_t capacity_;
};

}  // namespace hitch::hil::pxi::test
