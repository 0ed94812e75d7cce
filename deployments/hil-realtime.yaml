# The vehicle graph against a real-time HIL (hitch hil run --realtime --vehicle external):
# userspace CAN on the HIL's broker socket, GPS on its two pseudo-terminals. The io paths are
# relative: hitch run resolves them against --io-base OUT, the HIL's out directory (the HIL
# prints "hil ready: OUT" once they exist). The graph is vehicle.yaml's; only `io` differs.
base_rate_hz: 100
clock: monotonic
seed: 1
# SCHED_FIFO 80 and mlockall where the process may (root, or CAP_SYS_NICE / CAP_IPC_LOCK and
# rtprio / memlock limits); hitch run prints a warning for each that is refused and runs on.
realtime: {fifo_priority: 80, cpu: -1, lock_memory: true}
rate_groups:
  - {name: every_tick, divisor: 1}               # drivers, estimator window, supervisor, actuators
  - {name: command_50hz, divisor: 2}             # the ControlCommand the standby supervisor watches
  - {name: telemetry_10hz, divisor: 10, offset: 5}
  - {name: control_5hz, divisor: 20, offset: 1}  # paper section 4: one NMPC sample per 0.2 s
components:
  # The vehicle loop's phases (app/vehicle_graph/loop_components.hpp). The controller
  # comes last: while its worker solves it holds the loop.
  - {name: inputs, type: vehicle_inputs, rate_group: every_tick, budget_ms: 2}
  - {name: estimator, type: vehicle_estimator, rate_group: every_tick, budget_ms: 5}
  # Accepted operator commands, into the supervisor's step of the same tick (declared before
  # it: the data-flow order breaks ties by declaration, and the controller must stay last).
  - {name: operator, type: operator_commands, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: vehicle_supervisor, rate_group: every_tick, budget_ms: 2}
  - {name: controller, type: vehicle_controller, rate_group: control_5hz, budget_ms: 100, worker: true}
  # Health of each phase, as HealthReport samples.
  - {name: inputs_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: inputs, period_ms: 10}}
  - {name: estimator_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: estimator, period_ms: 10}}
  - {name: supervisor_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: supervisor, period_ms: 10}}
  - {name: controller_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: controller, period_ms: 200}}
  # What crosses to DDS (framework/dds/dds_port_components.hpp), off the real-time thread.
  - {name: command_out, type: dds_publish_control_command, rate_group: command_50hz, budget_ms: 1, parameters: {port: graph.command}}
  - {name: state_out, type: dds_publish_vehicle_state, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.state}}
  - {name: status_out, type: dds_publish_supervisor_status, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.status}}
  - {name: tractor_plan_out, type: dds_publish_plan, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.tractor_plan}}
  - {name: trailer_plan_out, type: dds_publish_plan, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.trailer_plan}}
  - {name: inputs_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.inputs_health}}
  - {name: estimator_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.estimator_health}}
  - {name: supervisor_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.supervisor_health}}
  - {name: controller_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.controller_health}}
  - {name: events, type: graph_events, rate_group: every_tick, budget_ms: 1, events: true, parameters: {port: graph.events}}
connections:
  - {from: inputs.health, to: inputs_health.in}
  - {from: estimator.health, to: estimator_health.in}
  - {from: supervisor.health, to: supervisor_health.in}
  - {from: controller.health, to: controller_health.in}
  - {from: supervisor.command, to: command_out.in}
  - {from: estimator.state, to: state_out.in}
  - {from: supervisor.status, to: status_out.in}
  - {from: operator.request, to: supervisor.operator_request}   # accepted operator commands
  - {from: controller.tractor_plan, to: tractor_plan_out.in}
  - {from: controller.trailer_plan, to: trailer_plan_out.in}
  - {from: inputs_health.out, to: inputs_health_out.in}
  - {from: estimator_health.out, to: estimator_health_out.in}
  - {from: supervisor_health.out, to: supervisor_health_out.in}
  - {from: controller_health.out, to: controller_health_out.in}
# The topics are those of framework/dds/hitch-dds.yaml, so `hitch supervisor`, `hitch monitor`
# and `hitch command` with that file talk to this graph.
dds:
  domain_id: 0
  partition: hitch
  qos:
    # The standby supervisor requests a 250 ms deadline and a 300 ms lease on the commands.
    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}
    plan: {reliability: reliable, depth: 1, lifespan_s: 0.4}
    telemetry: {reliability: best_effort, depth: 1, lifespan_s: 1.0}
    status: {reliability: reliable, depth: 1, durability: transient_local}
    stream: {reliability: reliable, history: keep_all}
  publish:
    - {port: graph.command, topic: hitch_control_command, qos: controller}
    - {port: graph.state, topic: hitch_vehicle_state, qos: telemetry}
    - {port: graph.status, topic: hitch_supervisor_status, qos: status}
    - {port: graph.tractor_plan, topic: hitch_plan_tractor, qos: plan}
    - {port: graph.trailer_plan, topic: hitch_plan_trailer, qos: plan}
    - {port: graph.inputs_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.estimator_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.supervisor_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.controller_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.events, topic: hitch_event, qos: stream}
  subscribe:
    - {port: graph.operator_command, topic: hitch_operator_command, qos: stream}
mission:
  path: {preset: paper}
  speed_mps: 1.0
  controller: cooperative
  reference: preview
  corridor_m: 1.0
io:
  gps:
    tractor: gps-tractor
    trailer: gps-trailer
    baud: 115200
    datum: {lat_deg: 50.864, lon_deg: 4.679, height_m: 60}   # the HIL's local frame
  can: {backend: userspace, socket: can.sock, node: HITCH_CTRL}
