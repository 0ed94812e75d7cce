#include "framework/runtime/port.hpp"

#include <cxxabi.h>

#include <cstdlib>
#include <cstring>
#include <memory>

#include "framework/runtime/component.hpp"

namespace hitch::rt {

std::string demangled_type_name(const char* mangled) {
  int status = 0;
  std::unique_ptr<char, void (*)(void*)> name(abi::__cxa_demangle(mangled, nullptr, nullptr, &status), std::free);
  return status == 0 && name ? std::string(name.get()) : std::string(mangled);
}

PortBase::PortBase(std::string name, const void* type_key, std::string type_name, std::size_t sample_bytes)
    : name_(std::move(name)), type_key_(type_key), type_name_(std::move(type_name)), sample_bytes_(sample_bytes) {}

OutputPortBase::OutputPortBase(Component& owner, std::string name, const void* key, std::string type_name,
                               std::size_t bytes)
    : PortBase(std::move(name), key, std::move(type_name), bytes) {
  owner.register_output(*this);
}

InputPortBase::InputPortBase(Component& owner, std::string name, const void* key, std::string type_name,
                             std::size_t bytes)
    : PortBase(std::move(name), key, std::move(type_name), bytes) {
  owner.register_input(*this);
}

void InputPortBase::latch(std::int64_t now_ns, std::int64_t activation_ns) noexcept {
  const std::uint64_t previous = sequence_;
  if (source_ != nullptr) {
    std::int64_t stamp = 0;
    const std::uint64_t seq = source_->load_published(latched_storage(), stamp);
    sequence_ = seq;
    stamp_ns_ = seq > 0 ? stamp : 0;
  }
  updated_ = sequence_ != previous && sequence_ > 0;
  // A never-written input ages from activation, so a missing producer is noticed as stale.
  age_ns_ = now_ns - (sequence_ > 0 ? stamp_ns_ : activation_ns);
}

void InputPortBase::inject(const void* bytes, std::int64_t stamp_ns, std::uint64_t sequence,
                           std::int64_t now_ns) noexcept {
  updated_ = sequence != sequence_ && sequence > 0;
  std::memcpy(latched_storage(), bytes, sample_bytes());
  stamp_ns_ = stamp_ns;
  sequence_ = sequence;
  age_ns_ = now_ns - stamp_ns;
}

void OutputPortBase::skip_in_replay(std::size_t offset, std::size_t size) {
  if (offset + size <= sample_bytes()) skipped_.push_back({offset, size});
}

void OutputPortBase::replay_compares(std::size_t offset, std::size_t size) {
  if (offset + size <= sample_bytes()) compared_.push_back({offset, size});
}

bool OutputPortBase::staged_matches(const void* recorded) const noexcept {
  const auto* a = static_cast<const unsigned char*>(staged_bytes());
  const auto* b = static_cast<const unsigned char*>(recorded);
  if (!compared_.empty()) {
    for (const Field& f : compared_) {
      if (std::memcmp(a + f.offset, b + f.offset, f.size) != 0) return false;
    }
    return true;
  }
  std::size_t at = 0;
  for (;;) {
    // The next skipped field at or after `at` (fields are few and may come in any order).
    std::size_t next = sample_bytes(), skip = 0;
    for (const Field& f : skipped_) {
      if (f.offset >= at && f.offset < next) {
        next = f.offset;
        skip = f.size;
      }
    }
    if (std::memcmp(a + at, b + at, next - at) != 0) return false;
    if (next >= sample_bytes()) return true;
    at = next + skip;
  }
}

}  // namespace hitch::rt
