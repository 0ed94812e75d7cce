#pragma once
// Faults injected into a running real-time HIL (`hitch hil inject --out OUT KIND key=value ...`,
// docs/hil.md): the fault is validated as a scenario's faults are, written as one file into
// OUT/inject/, and the HIL takes it at its next check (every 100 ms), starting it at that
// tick's time. From then on it is one of the run's faults: applied, logged in events.jsonl and
// judged in summary.json like a scheduled one. The HIL answers each file with NAME.accepted
// (the tick time it started at) or NAME.refused (why), which the CLI waits for.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hil/scenario/fault_spec.hpp"

namespace hitch::hil {

// One fault from its kind and key=value fields; at_s is the HIL's to set. Empty error on
// success, else "key: message" as a scenario file's would be.
std::optional<FaultSpec> parse_live_fault(const std::string& kind, const std::vector<std::string>& fields,
                                          std::string& error);

struct InjectOutcome {
  int exit_code = 1;  // 0 taken, 2 invalid (here or by the HIL), 1 no HIL took it
  std::string message;
};

// The CLI's side: validate, write, wait up to timeout_s for the HIL's answer.
InjectOutcome inject_live_fault(const std::string& out_dir, const std::string& kind,
                                const std::vector<std::string>& fields, double timeout_s);

// The HIL's side: OUT/inject/ while the run goes on (removed with what is left in it at the end).
class LiveFaultInbox {
 public:
  explicit LiveFaultInbox(std::string out_dir);
  ~LiveFaultInbox();
  LiveFaultInbox(const LiveFaultInbox&) = delete;
  LiveFaultInbox& operator=(const LiveFaultInbox&) = delete;

  // Takes the faults that arrived, in the order they were written, each starting at t_s; `add`
  // installs one in the run (empty on success, else why it cannot run) and its answer is
  // written back. Returns how many were added.
  std::size_t take(double t_s, const std::function<std::string(const FaultSpec&)>& add);

 private:
  std::string dir_;
};

}  // namespace hitch::hil
