#pragma once
// Typed ports between components. An OutputPort has one writer (its component); a write goes
// to a staging copy and the runtime publishes it (commit) when the step's result is accepted,
// stamped with the step's release time. An InputPort is latched by the runtime before each
// step, so a step sees one consistent snapshot of its inputs however long it runs. Nothing
// here allocates or locks after construction; T must be trivially copyable.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>
#include <type_traits>
#include <typeinfo>

#include "framework/runtime/seqlock.hpp"

namespace hitch::rt {

class Component;

// One address per sample type, to check connections without RTTI comparisons at run time.
template <typename T>
const void* port_type_key() noexcept {
  static const char key = 0;
  return &key;
}
std::string demangled_type_name(const char* mangled);

class PortBase {
 public:
  PortBase(const PortBase&) = delete;
  PortBase& operator=(const PortBase&) = delete;
  const std::string& name() const noexcept { return name_; }
  const void* type_key() const noexcept { return type_key_; }
  const std::string& type_name() const noexcept { return type_name_; }
  std::size_t sample_bytes() const noexcept { return sample_bytes_; }

 protected:
  PortBase(std::string name, const void* type_key, std::string type_name, std::size_t sample_bytes);
  ~PortBase() = default;

 private:
  std::string name_;
  const void* type_key_;
  std::string type_name_;
  std::size_t sample_bytes_;
};

class OutputPortBase : public PortBase {
 public:
  // Runtime side, on the cyclic thread.
  bool written() const noexcept { return written_; }
  virtual void commit(std::int64_t stamp_ns) noexcept = 0;         // publishes the staged sample
  virtual bool apply_fallback(std::int64_t stamp_ns) noexcept = 0;  // false: holds the last sample
  void discard_staged() noexcept { written_ = false; }
  virtual const void* staged_bytes() const noexcept = 0;
  // Any thread: the latest published sample; returns its sequence number (0 = none yet).
  virtual std::uint64_t load_published(void* out, std::int64_t& stamp_ns) const noexcept = 0;

  // A field replay does not compare: a measurement of the machine rather than a result of the
  // inputs (a solve's wall-clock time), or a pointer into the process (a string literal's
  // address differs between the recording process and the replaying one). At most
  // kMaxSkippedFields per port.
  // For a sample with padding (whose bytes no copy is bound to keep), replay_compares names
  // every field that replay compares instead; called at construction or configure.
  void skip_in_replay(std::size_t offset, std::size_t size);
  void replay_compares(std::size_t offset, std::size_t size);
  // Replay: the staged sample equals `recorded` in the compared fields (all but the skipped
  // ones when none is named).
  bool staged_matches(const void* recorded) const noexcept;

 protected:
  OutputPortBase(Component& owner, std::string name, const void* key, std::string type_name, std::size_t bytes);
  ~OutputPortBase() = default;
  bool written_ = false;

 private:
  struct Field {
    std::size_t offset = 0, size = 0;
  };
  std::vector<Field> skipped_;
  std::vector<Field> compared_;
};

class InputPortBase : public PortBase {
 public:
  bool connected() const noexcept { return source_ != nullptr || replay_connected_; }
  bool has_value() const noexcept { return sequence_ > 0; }
  bool updated() const noexcept { return updated_; }  // a new sample since the previous step
  std::int64_t stamp_ns() const noexcept { return stamp_ns_; }
  std::uint64_t sequence() const noexcept { return sequence_; }
  // Age of the latched sample at the step's release time; a large value when never written.
  double age_s() const noexcept { return static_cast<double>(age_ns_) * 1e-9; }
  std::int64_t age_ns() const noexcept { return age_ns_; }

  // Runtime side.
  void connect(const OutputPortBase& source) noexcept { source_ = &source; }
  // Replay: the input was connected in the recorded graph; its samples come from the record.
  void connect_for_replay() noexcept { replay_connected_ = true; }
  void latch(std::int64_t now_ns, std::int64_t activation_ns) noexcept;
  void inject(const void* bytes, std::int64_t stamp_ns, std::uint64_t sequence, std::int64_t now_ns) noexcept;
  virtual const void* latched_bytes() const noexcept = 0;

 protected:
  InputPortBase(Component& owner, std::string name, const void* key, std::string type_name, std::size_t bytes);
  ~InputPortBase() = default;
  virtual void* latched_storage() noexcept = 0;

 private:
  const OutputPortBase* source_ = nullptr;
  bool replay_connected_ = false;
  std::int64_t stamp_ns_ = 0;
  std::int64_t age_ns_ = 0;
  std::uint64_t sequence_ = 0;
  bool updated_ = false;
};

template <typename T>
class OutputPort final : public OutputPortBase {
  static_assert(std::is_trivially_copyable_v<T>, "port samples must be trivially copyable");

 public:
  using Shift = void (*)(T& sample);
  OutputPort(Component& owner, std::string name)
      : OutputPortBase(owner, std::move(name), port_type_key<T>(), demangled_type_name(typeid(T).name()), sizeof(T)) {}

  void write(const T& sample) noexcept {
    staged_ = sample;
    written_ = true;
  }
  // What the runtime publishes when a step misses its deadline: shift(last committed sample),
  // e.g. the previous plan shifted by one sample. Without a shift the last sample is held
  // (not republished), so its age grows and readers can see it go stale.
  void set_fallback(Shift shift) noexcept { shift_ = shift; }

  // Any thread: the latest published sample and its stamp.
  std::uint64_t read_latest(T& out, std::int64_t* stamp_ns = nullptr) const noexcept {
    Published p{};
    const std::uint64_t seq = published_.load(p);
    if (seq > 0) {
      out = p.sample;
      if (stamp_ns != nullptr) *stamp_ns = p.stamp_ns;
    }
    return seq;
  }

  void commit(std::int64_t stamp_ns) noexcept override {
    if (!written_) return;
    written_ = false;
    committed_ = staged_;
    has_committed_ = true;
    published_.store(Published{committed_, stamp_ns});
  }
  // Touches only the cyclic thread's copy: a worker may still be writing staged_ and written_.
  bool apply_fallback(std::int64_t stamp_ns) noexcept override {
    if (shift_ == nullptr || !has_committed_) return false;
    shift_(committed_);
    published_.store(Published{committed_, stamp_ns});
    return true;
  }
  const void* staged_bytes() const noexcept override { return &staged_; }
  std::uint64_t load_published(void* out, std::int64_t& stamp_ns) const noexcept override {
    Published p{};
    const std::uint64_t seq = published_.load(p);
    if (seq > 0) {
      std::memcpy(out, &p.sample, sizeof(T));
      stamp_ns = p.stamp_ns;
    }
    return seq;
  }

 private:
  struct Published {
    T sample;
    std::int64_t stamp_ns;
  };
  T staged_{};     // the writer's copy (the worker thread's, for a worker component)
  T committed_{};  // the cyclic thread's copy, which the fallback shifts
  bool has_committed_ = false;
  Shift shift_ = nullptr;
  Seqlock<Published> published_;
};

template <typename T>
class InputPort final : public InputPortBase {
  static_assert(std::is_trivially_copyable_v<T>, "port samples must be trivially copyable");

 public:
  InputPort(Component& owner, std::string name)
      : InputPortBase(owner, std::move(name), port_type_key<T>(), demangled_type_name(typeid(T).name()), sizeof(T)) {}
  const T& value() const noexcept { return latched_; }  // T{} until has_value()
  const void* latched_bytes() const noexcept override { return &latched_; }

 private:
  void* latched_storage() noexcept override { return &latched_; }
  T latched_{};
};

}  // namespace hitch::rt
