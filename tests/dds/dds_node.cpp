// hitch_dds_node: the other processes of the multi-process DDS tests and of the plan-exchange
// latency measurement. Every mode reads the same deployment file (its `dds` section):
//   hitch_dds_node controller FILE [SILENT_AFTER_S]
//                                             publish ControlCommand at 50 Hz until killed, or
//                                             fall silent (alive, not writing) after SILENT_AFTER_S
//   hitch_dds_node supervisor FILE SECONDS    run the supervisor process for SECONDS
//   hitch_dds_node state-echo FILE SECONDS    echo VehicleState samples back, sample + 1000
//   hitch_dds_node graph-status FILE MODE SECONDS
//                                             publish the graph's SupervisorStatus (engaged,
//                                             MODE) on graph.status every 50 ms
//   hitch_dds_node plan-peer FILE SECONDS     answer each tractor plan with a trailer plan
//   hitch_dds_node can-broker SOCKET SECONDS  run a userspace CAN broker (the HIL's side)
//   hitch_dds_node plan-latency FILE SAMPLES bridge|direct
//                                             measure plan exchange latency against plan-peer
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "supervisor/standby/supervisor_process.hpp"
#include "framework/can/userspace_can_bus.hpp"
#include "framework/dds/dds_bridge.hpp"
#include "framework/dds/dds_settings.hpp"

extern char** environ;

namespace {

using namespace hitch;
using namespace std::chrono_literals;

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1000000000 + now.tv_nsec;
}

struct Node {
  dds::DdsSettings settings;
  std::unique_ptr<dds::Participant> participant;
};

// `role`: the identity this node takes when the deployment (or HITCH_DDS_SECURITY_DIR) names
// a security directory: the process it stands in for.
bool open_node(const char* file, Node& node, const char* role) {
  std::string error;
  auto settings = dds::load_dds_settings(file, error);
  if (!settings) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  node.settings = *settings;
  auto opened = dds::Participant::open(node.settings, role);
  if (!opened.participant) {
    std::fprintf(stderr, "%s\n", opened.error.c_str());
    return false;
  }
  node.participant = std::move(opened.participant);
  return true;
}

template <typename T>
dds_entity_t endpoint(Node& node, const char* port, bool publish) {
  const dds::PortBinding* binding = publish ? node.settings.find_publish(port) : node.settings.find_subscribe(port);
  std::string error;
  if (binding == nullptr) {
    std::fprintf(stderr, "no binding for %s\n", port);
    return -1;
  }
  const dds_entity_t topic = node.participant->topic(dds::TopicType<T>::descriptor(), binding->topic, error);
  const dds_entity_t entity = topic < 0 ? topic
                              : publish ? node.participant->writer(topic, node.settings.profile(*binding), error)
                                        : node.participant->reader(topic, node.settings.profile(*binding), error);
  if (entity < 0) std::fprintf(stderr, "%s: %s\n", port, error.c_str());
  return entity;
}

// Waits for one sample on reader, up to timeout; true if one was taken into out.
template <typename T>
bool take_one(dds_entity_t waitset, dds_entity_t reader, T& out, dds_duration_t timeout) {
  for (int attempt = 0; attempt < 2; ++attempt) {
    void* samples[1] = {&out};
    dds_sample_info_t info{};
    if (dds_take(reader, samples, &info, 1, 1) == 1 && info.valid_data) return true;
    if (attempt == 0) dds_waitset_wait(waitset, nullptr, 0, timeout);
  }
  return false;
}

int run_controller(const char* file, double silent_after_s) {
  Node node;
  if (!open_node(file, node, "graph")) return 2;
  const dds_entity_t writer = endpoint<hitch_msg_ControlCommand>(node, "controller.command", true);
  if (writer < 0) return 2;
  hitch_msg_ControlCommand command{};
  command.tractor_steer_rad = 0.15;
  command.trailer_steer_rad = -0.05;
  command.speed_mps = 1.0;
  const std::int64_t silent_at = silent_after_s > 0 ? monotonic_ns() + static_cast<std::int64_t>(silent_after_s * 1e9) : INT64_MAX;
  while (!g_stop.load()) {
    command.stamp_ns = monotonic_ns();
    ++command.sample;
    if (command.stamp_ns < silent_at) dds_write(writer, &command);
    std::this_thread::sleep_for(20ms);
  }
  return 0;
}

int run_state_echo(const char* file, double seconds) {
  Node node;
  if (!open_node(file, node, "graph")) return 2;
  const dds_entity_t reader = endpoint<hitch_msg_VehicleState>(node, "echo.state_in", false);
  const dds_entity_t writer = endpoint<hitch_msg_VehicleState>(node, "echo.state_out", true);
  if (reader < 0 || writer < 0) return 2;
  const dds_entity_t waitset = dds_create_waitset(node.participant->handle());
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(waitset, reader, reader);
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (!g_stop.load() && monotonic_ns() < end) {
    hitch_msg_VehicleState state{};
    if (!take_one(waitset, reader, state, DDS_MSECS(50))) continue;
    state.sample += 1000;
    dds_write(writer, &state);
  }
  return 0;
}

int run_graph_status(const char* file, const char* mode, double seconds) {
  Node node;
  if (!open_node(file, node, "graph")) return 2;
  const dds_entity_t writer = endpoint<hitch_msg_SupervisorStatus>(node, "graph.status", true);
  if (writer < 0) return 2;
  hitch_msg_SupervisorStatus status{};
  status.source = hitch_msg_SUPERVISOR_GRAPH;
  dds::copy_bounded(status.mode, mode);
  status.engaged = true;
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (!g_stop.load() && monotonic_ns() < end) {
    status.stamp_ns = monotonic_ns();
    dds_write(writer, &status);
    std::this_thread::sleep_for(50ms);
  }
  return 0;
}

// The trailer side: each tractor plan is answered at once with a trailer plan of the same
// sample; its stamp_ns is the time the tractor plan was taken here (same machine clock).
int run_plan_peer(const char* file, double seconds) {
  Node node;
  if (!open_node(file, node, "trailer")) return 2;
  const dds_entity_t reader = endpoint<hitch_msg_Plan>(node, "trailer.tractor_plan", false);
  const dds_entity_t writer = endpoint<hitch_msg_Plan>(node, "trailer.plan", true);
  if (reader < 0 || writer < 0) return 2;
  const dds_entity_t waitset = dds_create_waitset(node.participant->handle());
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(waitset, reader, reader);
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (!g_stop.load() && monotonic_ns() < end) {
    hitch_msg_Plan plan{};
    if (!take_one(waitset, reader, plan, DDS_MSECS(50))) continue;
    if (plan.source != hitch_msg_PLAN_TRACTOR) continue;
    hitch_msg_Plan reply = plan;
    reply.stamp_ns = monotonic_ns();
    reply.source = hitch_msg_PLAN_TRAILER;
    // A stand-in for the iDiNMPC: the reply depends on every received input.
    for (std::uint16_t i = 0; i < reply.steps && i < hitch_msg_kPlanMaxSteps; ++i) reply.steer_rad[i] = -0.5 * plan.steer_rad[i];
    dds_write(writer, &reply);
  }
  return 0;
}

int run_can_broker(const char* socket_path, double seconds) {
  auto opened = can::CanBroker::open(can::CanBrokerConfig{socket_path, 8, 16, 1});
  if (!opened.broker) {
    std::fprintf(stderr, "%s\n", opened.error.c_str());
    return 2;
  }
  const std::int64_t end = monotonic_ns() + static_cast<std::int64_t>(seconds * 1e9);
  while (!g_stop.load() && monotonic_ns() < end) {
    opened.broker->wait(5);
    opened.broker->service(monotonic_ns());
  }
  return 0;
}

pid_t spawn_self(const char* self, std::vector<std::string> args) {
  std::vector<char*> argv;
  std::string program = self;
  argv.push_back(program.data());
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  return posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) == 0 ? pid : -1;
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const std::size_t index = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[index];
}

// The tractor side: pushes its plan through the DDS bridge as the real-time thread would
// (bridge), or writes it from this thread (direct: the transport alone), and measures
// push -> taken by the trailer process (one way) and push -> reply taken here (round trip).
// Samples start at pseudo-random gaps of 2..7 ms so that no thread's phase locks to them.
int run_plan_latency(const char* self, const char* file, int samples, bool through_bridge) {
  const pid_t peer = spawn_self(self, {"plan-peer", file, "120"});
  if (peer < 0) return 2;
  Node node;
  if (!open_node(file, node, "tractor")) return 2;
  const dds::PortBinding* out = node.settings.find_publish("tractor.plan");
  const dds_entity_t reader = endpoint<hitch_msg_Plan>(node, "tractor.trailer_plan", false);
  if (out == nullptr || reader < 0) return 2;
  dds::DdsBridge bridge(*node.participant, 1000us);
  std::string error;
  auto* publisher = bridge.add_publisher<hitch_msg_Plan>(out->topic, node.settings.profile(*out), 4, error);
  const dds_entity_t direct_writer = endpoint<hitch_msg_Plan>(node, "tractor.plan", true);
  if (publisher == nullptr || direct_writer < 0 || !bridge.start(error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  const dds_entity_t waitset = dds_create_waitset(node.participant->handle());
  dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS);
  dds_waitset_attach(waitset, reader, reader);
  std::vector<double> one_way_us, round_trip_us;
  int lost = 0;
  std::uint64_t gap_state = 1;
  hitch_msg_Plan plan{};
  plan.source = hitch_msg_PLAN_TRACTOR;
  plan.steps = 15;  // t_h = 3 s at 5 Hz
  plan.step_s = 0.2;
  for (int k = -50; k < samples; ++k) {  // the first 50 exchanges warm up discovery and caches
    plan.sample = static_cast<std::uint32_t>(k + 50);
    for (int i = 0; i < plan.steps; ++i) plan.steer_rad[i] = 0.01 * i;
    plan.stamp_ns = monotonic_ns();
    if (through_bridge) {
      publisher->publish(plan);
    } else {
      dds_write(direct_writer, &plan);
    }
    hitch_msg_Plan reply{};
    bool answered = false;
    const std::int64_t give_up = plan.stamp_ns + 2'000'000'000;
    while (!answered && monotonic_ns() < give_up) {
      answered = take_one(waitset, reader, reply, DDS_MSECS(100)) && reply.sample == plan.sample;
    }
    const std::int64_t back = monotonic_ns();
    if (!answered) {
      lost += k >= 0 ? 1 : 0;
      continue;
    }
    if (k >= 0) {
      one_way_us.push_back(static_cast<double>(reply.stamp_ns - plan.stamp_ns) * 1e-3);
      round_trip_us.push_back(static_cast<double>(back - plan.stamp_ns) * 1e-3);
    }
    gap_state = gap_state * 6364136223846793005ULL + 1442695040888963407ULL;
    std::this_thread::sleep_for(std::chrono::microseconds(2000 + static_cast<int>((gap_state >> 33) % 5000)));
  }
  kill(peer, SIGTERM);
  waitpid(peer, nullptr, 0);
  if (one_way_us.empty()) return 1;
  std::printf("{\"path\":\"%s\",\"samples\":%zu,\"lost\":%d,\"one_way_us\":{\"median\":%.1f,\"p99\":%.1f,\"max\":%.1f},"
              "\"round_trip_us\":{\"median\":%.1f,\"p99\":%.1f,\"max\":%.1f}}\n",
              through_bridge ? "bridge" : "direct", one_way_us.size(), lost, percentile(one_way_us, 0.5), percentile(one_way_us, 0.99),
              percentile(one_way_us, 1.0), percentile(round_trip_us, 0.5), percentile(round_trip_us, 0.99),
              percentile(round_trip_us, 1.0));
  return lost == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  signal(SIGTERM, on_signal);
  signal(SIGINT, on_signal);
  const std::string mode = argc > 1 ? argv[1] : "";
  if (mode == "controller" && (argc == 3 || argc == 4)) return run_controller(argv[2], argc == 4 ? std::atof(argv[3]) : 0);
  if (mode == "state-echo" && argc == 4) return run_state_echo(argv[2], std::atof(argv[3]));
  if (mode == "graph-status" && argc == 5) return run_graph_status(argv[2], argv[3], std::atof(argv[4]));
  if (mode == "plan-peer" && argc == 4) return run_plan_peer(argv[2], std::atof(argv[3]));
  if (mode == "plan-latency" && argc == 5) {
    return run_plan_latency(argv[0], argv[2], std::atoi(argv[3]), std::string(argv[4]) != "direct");
  }
  if (mode == "can-broker" && argc == 4) return run_can_broker(argv[2], std::atof(argv[3]));
  if (mode == "supervisor" && argc == 4) {
    std::string error;
    const auto config = operator_io::load_supervisor_config(argv[2], error);
    if (!config) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return 2;
    }
    return operator_io::run_supervisor_process(*config, g_stop, std::atof(argv[3]));
  }
  std::fprintf(stderr, "usage: hitch_dds_node controller|state-echo|graph-status|plan-peer|plan-latency|can-broker|supervisor FILE [ARG...]\n");
  return 2;
}
