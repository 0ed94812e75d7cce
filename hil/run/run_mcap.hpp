#pragma once
// run.mcap of a HIL run (docs/foxglove.md): the channels the Foxglove bridge serves, stamped in
// simulated time, so a finished run opens in Foxglove and scrubs. One message per channel per
// control sample (the trace's rows) and one per supervisor event:
//  - /hitch/vehicle_state, /hitch/control_command, /hitch/supervisor_status as the vehicle
//    publishes them over DDS (the fields the HIL observes; hitch.msg.* schemas);
//  - /tf, /scene (the path and the corridor once at t = 0, then both bodies), /gps/tractor and
//    /gps/trailer (each body's reference point at the receivers' datum), all from the plant's
//    truth: the scene shows where the vehicle is, /hitch/vehicle_state what it estimates;
//  - /hitch/events and /log, one message per supervisor event.
// The plans and health reports exist only on DDS; the bridge serves them live.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "framework/mcap/mcap_writer.hpp"
#include "hil/run/trace_csv.hpp"
#include "contracts/supervisor/supervisor_output.hpp"
#include "contracts/supervisor/supervisor_event.hpp"

namespace hitch::reference { class Path; }
namespace hitch::pxi { struct PxiHilConfig; }

namespace hitch::hil {

struct DrawbarGeometry;
struct RichPlantConfig;
struct Scenario;

struct McapRunInfo {
  const reference::Path* path = nullptr;
  double corridor_m = 1.0;
  const DrawbarGeometry* geometry = nullptr;
  double datum_lat_deg = 0.0, datum_lon_deg = 0.0, datum_height_m = 0.0;  // the local frame's origin
  double antenna_height_m = 2.0;
  std::string scenario;  // name, recorded as the file's metadata with the seed
  std::uint64_t seed = 0;
  bool realtime = false;
};

McapRunInfo mcap_run_info(const Scenario& scenario, const reference::Path& path, const RichPlantConfig& plant,
                          const pxi::PxiHilConfig& pxi, std::uint64_t seed, bool realtime);

class RunMcap {
 public:
  bool open(const std::string& path, const McapRunInfo& info, std::string& error);
  // One control sample, the trace's row of it and the supervisor's output (an external vehicle:
  // the idle output, and no vehicle messages).
  void sample(const TraceRow& row, const supervisor::SupervisorOutput& output, bool vehicle_observed);
  void events(std::span<const supervisor::SupervisorEvent> events);
  bool close(std::string& error);

 private:
  void put(std::size_t channel, std::uint64_t t_ns, const std::string& json);

  mcap::Writer writer_;
  McapRunInfo info_;
  std::array<std::uint16_t, 12> channel_ids_{};  // by foxglove::vehicle_channels() index
  std::uint32_t sample_ = 0;
};

}  // namespace hitch::hil
