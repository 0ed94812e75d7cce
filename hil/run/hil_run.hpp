#pragma once
// `hitch hil run` (docs/hil-interface.md, docs/hil.md): the rich tractor-drawbar-trailer plant
// behind the PXI devices (serial RTK receivers on pseudo-terminals, CAN nodes), the vehicle
// (its component graph, built by the composition layer) talking to them through hitch's own drivers, the scenario's faults
// and the judge; summary.json, trace.csv, events.jsonl, can.log and the two .nmea files.
// Modes:
//  - lockstep (default): simulated time in 10 ms ticks, the CAN bus in process, deterministic;
//    nothing reads a wall clock except the solver-time and wall_time_s statistics;
//  - realtime: the same loop paced by the wall clock, CAN through a broker on OUT/can.sock;
//  - realtime with an external vehicle: the HIL alone; the vehicle is another process that
//    connects to OUT/can.sock and the receivers' lines OUT/gps-tractor, OUT/gps-trailer.
#include <atomic>
#include <functional>
#include <optional>
#include <string>

#include "framework/dds/dds_settings.hpp"
#include "hil/run/run_logs.hpp"
#include "hil/run/vehicle_under_test.hpp"
#include "hil/scenario/scenario.hpp"

namespace hitch::hil {

struct RunOptions {
  std::string out_dir;
  std::optional<std::uint64_t> seed;  // overrides the scenario's
  bool realtime = false;              // wall clock, CAN broker on out_dir/can.sock
  bool external_vehicle = false;      // realtime only: no vehicle in this process
  // An external vehicle's DDS (the dds section with monitor.events and monitor.status): its
  // supervisor's modes are read from it (external_modes.hpp). Empty: not recorded.
  std::optional<dds::DdsSettings> vehicle_dds;
  std::string deployment;             // the vehicle's deployment file; empty: the default
  std::string record_path;            // non-empty: the vehicle graph's record log (hitch replay)
  VehicleFactory make_vehicle;        // empty: default_vehicle_factory()
  // Called once the devices exist (external vehicle: the socket and the symlinks), before the
  // first tick.
  std::function<void(const std::string& out_dir)> on_ready;
  // Which bulky logs stay (run_logs.hpp); summary.json records the policy and the outcome.
  KeepLogs keep_logs = KeepLogs::kAll;
  // Called once every output is written, before bulky logs are removed (the plots read them).
  std::function<bool(const std::string& out_dir, std::string& error)> on_outputs_written;
  // Polled once a tick: when it turns true (a SIGINT or SIGTERM, tools/hitch/stop_signals.hpp)
  // the run stops before its next tick and writes what it has, summary.json with
  // "interrupted": true, and keeps its logs whatever keep_logs says (on_outputs_written is not
  // called: the plots are of whole runs).
  const std::atomic<bool>* stop = nullptr;
};

struct RunOutcome {
  bool completed = false;      // the run reached its end (summary.json written)
  bool interrupted = false;    // stopped by RunOptions::stop; summary.json written with what it had
  std::string error;           // why hitch could not run or write its outputs
  std::string summary_path;
  bool bulky_logs_kept = true;
  bool vehicle_refused = false;  // the vehicle could not be built from its deployment (error says where)
};

RunOutcome run_scenario(const Scenario& scenario, const RunOptions& options);

}  // namespace hitch::hil
