#pragma once
// Re-runs a recorded vehicle graph from its record log (framework/runtime/record_log.hpp):
// every component of the deployment that is driven by its ports alone is built fresh from the
// registry, configured with the deployment's parameters and seed, and replayed (rt::replay_
// component); each output it writes is compared byte for byte with the recorded one. The
// drivers (their inputs are devices, not ports), the DDS components and the operator's are
// not replayed: their recorded outputs are what the others receive.
#include <cstdint>
#include <string>
#include <vector>

#include "framework/runtime/deployment.hpp"
#include "framework/runtime/record_log.hpp"
#include "framework/runtime/registry.hpp"
#include "framework/runtime/replay.hpp"

namespace hitch::app {

struct ComponentReplay {
  std::string name;
  std::string type;
  rt::ReplayResult result;
};

struct GraphReplay {
  std::string error;                        // the log does not fit the deployment
  std::vector<ComponentReplay> components;  // in deployment order
  std::vector<std::string> not_replayed;    // drivers and I/O components
  bool identical() const;
  // The replayed component whose first mismatch came earliest, or null.
  const ComponentReplay* first_mismatch() const;
};

// Whether a component type's inputs are devices or other processes (never replayed): the
// drivers, the actuator output, the operator's and every DDS bridge component ("dds_...").
bool is_io_component_type(const std::string& type);

GraphReplay replay_graph(const rt::RecordedLog& log, const rt::Deployment& deployment,
                         const rt::ComponentRegistry& registry);

}  // namespace hitch::app
