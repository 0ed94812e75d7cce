// `hitch run --deployment FILE`: the vehicle graph in its own process, in real time. The
// deployment file chooses the I/O (the HIL's broker socket and pseudo-terminals, or SocketCAN and
// the receivers' serial devices), the graph of runtime components (app/vehicle_components, the
// same component types the HIL runs) and what crosses to DDS (app/vehicle_graph).
#include <fmt/core.h>
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "components/operator/key_file.hpp"
#include "app/vehicle_components/vehicle_components.hpp"
#include "app/vehicle_graph/graph_vehicle.hpp"
#include "app/vehicle_graph/operator_gateway.hpp"
#include "app/vehicle_graph/telemetry_components.hpp"
#include "app/vehicle_graph/vehicle_replay.hpp"
#include "contracts/supervisor/mode.hpp"
#include "framework/dds/dds_port_components.hpp"
#include "framework/runtime/realtime.hpp"
#include "framework/runtime/runtime.hpp"
#include "tools/hitch/command_registry.hpp"
#include "tools/hitch/stop_signals.hpp"

namespace {

namespace vg = hitch::vehicle_graph;

// The first signal is recorded as for every long-running command (stop_signals.hpp: exit 128 +
// its number) and stops the graph; request_stop() is one atomic store, safe in a handler.
std::atomic<hitch::rt::Runtime*> g_running_graph{nullptr};
extern "C" void on_run_stop_signal(int signal_number) {
  hitch::cli::detail::on_stop_signal(signal_number);
  if (hitch::rt::Runtime* runtime = g_running_graph.load()) runtime->request_stop();
}

struct RunOptions {
  std::string deployment;
  std::string out = "out/run";
  std::string io_base;
  std::string dbc = "schemas/hitch.dbc";
  std::string key_file;
  std::string record_path;
  double run_for_s = 0;
  int bridge_priority = 0;  // 0: the control thread's priority minus 10
};

int fail(const std::string& what) {
  fmt::print(stderr, "hitch run: {}\n", what);
  return 2;
}

int run_graph(const RunOptions& options) {
  auto load = vg::load_graph_deployment(options.deployment, options.io_base);
  if (!load.ok()) {
    for (const auto& e : load.errors) fmt::print(stderr, "{}\n", e.to_string());
    return 2;
  }
  const vg::GraphDeployment& deployment = *load.deployment;
  if (deployment.runtime.clock != hitch::rt::ClockKind::monotonic) {
    return fail(options.deployment + ": clock must be monotonic for hitch run (simulated is the HIL's lockstep)");
  }
  std::error_code ec;
  std::filesystem::create_directories(options.out, ec);
  if (ec) return fail(options.out + ": " + ec.message());

  std::optional<hitch::operator_io::CommandKey> key;
  std::string error;
  if (!options.key_file.empty()) {
    hitch::operator_io::CommandKey loaded;
    if (!hitch::operator_io::load_key_file(options.key_file, loaded, error)) return fail(error);
    key = std::move(loaded);
  }
  auto opened = hitch::dds::Participant::open(deployment.dds, "graph");
  if (!opened.participant) return fail(opened.error);
  hitch::dds::DdsBridge bridge(*opened.participant, std::chrono::milliseconds(20));
  auto vehicle = vg::GraphVehicle::create(deployment, options.dbc, nullptr, error);
  if (!vehicle) return fail(error);
  vg::TelemetryContext telemetry;
  telemetry.bridge = &bridge;
  telemetry.dds = &deployment.dds;
  auto gateway = vg::OperatorGateway::open(*opened.participant, deployment.dds, std::move(key), {}, error);
  if (!gateway) return fail(error);

  hitch::rt::ComponentRegistry registry;
  hitch::app::register_vehicle_components(registry, vehicle->setup(), vehicle->devices());
  vg::register_telemetry_components(registry, vehicle->setup(), telemetry);
  hitch::dds::register_dds_components(registry, bridge, deployment.dds);
  vg::register_operator_component(registry, *gateway);
  hitch::rt::RuntimeOptions runtime_options;
  runtime_options.event_sink = hitch::rt::EventLog::file_sink(options.out + "/runtime-events.log");
  if (!options.record_path.empty()) {
    // The deployment as this run read it, so that a replay at a desk rebuilds the same graph
    // whatever happens to the file on the vehicle afterwards.
    std::ifstream in(options.deployment);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) return fail("--record: cannot read " + options.deployment + " back for the record");
    runtime_options.record_path = options.record_path;
    // In real time a full queue drops (counted in run-summary.json) rather than wait: 8192
    // slots (about 34 MB) hold about a second of the graph's records if the disk stalls.
    runtime_options.record_capacity = 8192;
    runtime_options.record_metadata = vg::vehicle_record_metadata(options.deployment, options.io_base, text.str());
  }
  auto built = hitch::rt::Runtime::build(deployment.runtime, registry, runtime_options);
  if (!built.runtime) {
    for (const auto& e : built.errors) fmt::print(stderr, "{}\n", e.to_string());
    return 2;
  }
  hitch::rt::Runtime& runtime = *built.runtime;
  vehicle->attach(runtime);
  telemetry.component_names = runtime.component_names();

  // The bridge and the gateway first, at their own priority; then the cyclic thread takes
  // SCHED_FIFO and the locked memory, so the worker threads activate() creates inherit it.
  if (!bridge.start(error)) return fail(error);
  gateway->start();
  const int fifo = deployment.runtime.realtime.fifo_priority;
  const int bridge_priority = options.bridge_priority > 0 ? options.bridge_priority : std::max(1, fifo - 10);
  if (fifo > 0) {
    for (const auto& w : bridge.set_fifo_priority(bridge_priority)) fmt::print(stderr, "hitch run: warning: {}\n", w);
  }
  for (const auto& w : hitch::rt::apply_realtime_settings(deployment.runtime.realtime)) {
    fmt::print(stderr, "hitch run: warning: {}\n", w);
  }
  if (!runtime.activate()) {
    for (const auto& w : runtime.warnings()) fmt::print(stderr, "hitch run: {}\n", w);
    return 2;
  }
  fmt::print("hitch run: {} running, {} components, CAN {}, GPS {} / {}, DDS domain {} partition {}\n",
             options.deployment, runtime.component_names().size(),
             deployment.io.can.backend == hitch::vehicle_io::CanBackend::kUserspace ? deployment.io.can.socket_path
                                                                                    : deployment.io.can.interface_name,
             deployment.io.gps.tractor.device_path, deployment.io.gps.trailer.device_path, deployment.dds.domain_id,
             deployment.dds.partition);
  std::fflush(stdout);
  g_running_graph.store(&runtime);
  struct sigaction action {};
  action.sa_handler = on_run_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  hitch::rt::LatenessStats lateness(static_cast<std::size_t>(std::min(options.run_for_s > 0 ? options.run_for_s : 3600.0, 3600.0) * 100.0) + 16);
  // Applied again by run_realtime (already in place): its warnings were printed above.
  (void)runtime.run_realtime(options.run_for_s > 0 ? options.run_for_s : 1e9, &lateness);
  g_running_graph.store(nullptr);
  runtime.deactivate();
  gateway->stop();
  bridge.stop();
  const auto stats = runtime.stats();
  const std::string summary = fmt::format(
      "{{\"ticks\":{},\"late_ticks\":{},\"max_tick_us\":{:.1f},\"wake_p50_us\":{:.1f},\"wake_p99_us\":{:.1f},"
      "\"control_samples\":{},\"started\":{},\"mode\":\"{}\",\"operator_accepted\":{},"
      "\"operator_refused\":{},\"supervisor_events_dropped\":{},\"records_dropped\":{}}}",
      stats.ticks, stats.late_ticks, static_cast<double>(stats.max_tick_ns) * 1e-3,
      static_cast<double>(lateness.percentile_ns(50)) * 1e-3, static_cast<double>(lateness.percentile_ns(99)) * 1e-3,
      telemetry.control_samples.load(), telemetry.estimator_started.load(),
      hitch::supervisor::to_string(telemetry.mode.load()), gateway->counts().accepted.load(),
      gateway->counts().refused.load(), telemetry.supervisor_events_dropped.load(), stats.records_dropped);
  fmt::print("hitch run: stopped {}\n", summary);
  std::ofstream(options.out + "/run-summary.json") << summary << "\n";
  return hitch::cli::exit_code_after_signals(0);
}

const bool registered = hitch::cli::register_command(
    "run", "Run the vehicle graph of a deployment file in real time (the HIL's I/O or the vehicle's)",
    [](CLI::App& sub) {
      auto options = std::make_shared<RunOptions>();
      sub.add_option("--deployment", options->deployment, "deployment file: graph, io, dds and mission sections")
          ->required()
          ->check(CLI::ExistingFile);
      sub.add_option("--out", options->out, "where runtime-events.log and run-summary.json go");
      sub.add_option("--io-base", options->io_base,
                     "directory the deployment's relative io paths are resolved against (the HIL's out directory)");
      sub.add_option("--dbc", options->dbc, "the CAN database")->check(CLI::ExistingFile);
      sub.add_option("--key", options->key_file, "operator key file (owner-only); without it every command is refused");
      sub.add_option("--record", options->record_path,
                     "write the runtime's record log of every component input to FILE (for hitch replay)");
      sub.add_option("--run-for-s", options->run_for_s, "stop after this many seconds (0: until SIGINT/SIGTERM)")
          ->check(CLI::NonNegativeNumber);
      sub.add_option("--bridge-priority", options->bridge_priority,
                     "SCHED_FIFO priority of the DDS bridge threads (default: the control thread's minus 10)")
          ->check(CLI::Range(0, 99));
      sub.callback([options] { hitch::cli::set_exit_code(run_graph(*options)); });
    });

}  // namespace
