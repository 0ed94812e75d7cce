# The vehicle graph on the tractor: SocketCAN on can0, the RTK receivers on their serial
# devices (udev names). The graph is hil-realtime.yaml's; only `io` differs.
base_rate_hz: 100
clock: monotonic
seed: 1
# SCHED_FIFO 80 and mlockall where the process may (root, or CAP_SYS_NICE / CAP_IPC_LOCK and
# rtprio / memlock limits); hitch run prints a warning for each that is refused and runs on.
realtime: {fifo_priority: 80, cpu: -1, lock_memory: true}
rate_groups:
  - {name: every_tick, divisor: 1}                # drivers, low-level loops, supervisor, actuators
  - {name: estimator_20hz, divisor: 5, offset: 3}  # the receivers' epochs arrive at 5k + 3
  - {name: control_5hz, divisor: 20, offset: 6}   # paper section 4: one NMPC sample per 0.2 s
  - {name: command_50hz, divisor: 2}              # the ControlCommand the standby supervisor watches
  - {name: telemetry_10hz, divisor: 10, offset: 5}
components:
  # The graph of the HIL's runs (hil-realtime-inprocess.yaml): the estimator and the controllers
  # are workers that publish on completion; a solve that hangs is abandoned at its deadline and
  # the supervisor and the actuator output step on.
  - {name: tractor_gps, type: gps_receiver, rate_group: every_tick, budget_ms: 2, parameters: {antenna: tractor}}
  - {name: trailer_gps, type: gps_receiver, rate_group: every_tick, budget_ms: 2, parameters: {antenna: trailer}}
  - {name: can_input, type: can_sensor_input, rate_group: every_tick, budget_ms: 1}
  - {name: lowlevel, type: lowlevel, rate_group: every_tick, budget_ms: 1}
  - {name: estimator, type: estimator, rate_group: estimator_20hz, budget_ms: 25, worker: true, publish: on_completion}
  - {name: reference, type: reference, rate_group: control_5hz, budget_ms: 2}
  - {name: cooperative_tractor, type: cooperative_tractor, rate_group: control_5hz, budget_ms: 100, worker: true, publish: on_completion}
  - {name: cooperative_trailer, type: cooperative_trailer, rate_group: control_5hz, budget_ms: 100, worker: true, publish: on_completion}
  - {name: centralized, type: centralized, rate_group: control_5hz, budget_ms: 100, worker: true, publish: on_completion}
  - {name: decentralized, type: decentralized, rate_group: control_5hz, budget_ms: 100, worker: true, publish: on_completion}
  # Accepted operator commands, into the supervisor's step of the same tick.
  - {name: operator, type: operator_commands, rate_group: every_tick, budget_ms: 1}
  - {name: supervisor, type: vehicle_supervisor, rate_group: every_tick, budget_ms: 2, events: true}
  - {name: safe_stop, type: safe_stop, rate_group: every_tick, budget_ms: 1}  # the stop's commands, after the supervisor's step
  - {name: restarter, type: controller_restarter, rate_group: every_tick, budget_ms: 1}  # applies the supervisor's restarts
  - {name: actuators, type: actuator_output, rate_group: every_tick, budget_ms: 1}
  # Telemetry (app/vehicle_graph/telemetry_components.hpp) and what crosses to DDS
  # (framework/dds/dds_port_components.hpp, off the real-time thread).
  - {name: telemetry, type: vehicle_telemetry, rate_group: every_tick, budget_ms: 1}
  - {name: tractor_plan, type: plan_telemetry, rate_group: every_tick, budget_ms: 1, parameters: {body: tractor, step_ms: 200}}
  - {name: trailer_plan, type: plan_telemetry, rate_group: every_tick, budget_ms: 1, parameters: {body: trailer, step_ms: 200}}
  - {name: estimator_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: estimator, period_ms: 50}}
  - {name: supervisor_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: supervisor, period_ms: 10}}
  - {name: controller_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: cooperative_tractor, period_ms: 200}}
  - {name: lowlevel_health, type: health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {component: lowlevel, period_ms: 10}}
  - {name: command_out, type: dds_publish_control_command, rate_group: command_50hz, budget_ms: 1, parameters: {port: graph.command}}
  - {name: state_out, type: dds_publish_vehicle_state, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.state}}
  - {name: status_out, type: dds_publish_supervisor_status, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.status}}
  - {name: tractor_plan_out, type: dds_publish_plan, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.tractor_plan}}
  - {name: trailer_plan_out, type: dds_publish_plan, rate_group: every_tick, budget_ms: 1, parameters: {port: graph.trailer_plan}}
  - {name: estimator_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.estimator_health}}
  - {name: supervisor_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.supervisor_health}}
  - {name: controller_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.controller_health}}
  - {name: lowlevel_health_out, type: dds_publish_health_report, rate_group: telemetry_10hz, budget_ms: 1, parameters: {port: graph.lowlevel_health}}
  - {name: events, type: graph_events, rate_group: every_tick, budget_ms: 1, events: true, parameters: {port: graph.events}}
connections:
  - {from: can_input.sensors, to: lowlevel.sensors}
  - {from: safe_stop.command, to: lowlevel.command, delayed: true}
  - {from: supervisor.status, to: lowlevel.supervision, delayed: true}
  - {from: supervisor.status, to: estimator.supervision, delayed: true}
  - {from: tractor_gps.fix, to: estimator.tractor_fix}
  - {from: trailer_gps.fix, to: estimator.trailer_fix}
  - {from: lowlevel.state, to: estimator.lowlevel}
  - {from: can_input.sensors, to: estimator.sensors}
  - {from: estimator.estimate, to: reference.estimate}
  - {from: lowlevel.state, to: reference.lowlevel}
  - {from: reference.nodes, to: cooperative_tractor.nodes}
  - {from: reference.nodes, to: cooperative_trailer.nodes}
  - {from: reference.nodes, to: centralized.nodes}
  - {from: reference.nodes, to: decentralized.nodes}
  - {from: supervisor.mode, to: cooperative_tractor.mode, delayed: true}
  - {from: supervisor.mode, to: cooperative_trailer.mode, delayed: true}
  - {from: supervisor.mode, to: centralized.mode, delayed: true}
  - {from: supervisor.mode, to: decentralized.mode, delayed: true}
  - {from: cooperative_trailer.plan, to: cooperative_tractor.partner_plan, delayed: true}
  - {from: cooperative_tractor.plan, to: cooperative_trailer.partner_plan, delayed: true}
  - {from: tractor_gps.fix, to: supervisor.tractor_fix}
  - {from: trailer_gps.fix, to: supervisor.trailer_fix}
  - {from: estimator.estimate, to: supervisor.estimate}
  - {from: can_input.sensors, to: supervisor.sensors}
  - {from: can_input.can_status, to: supervisor.can_status}
  - {from: lowlevel.state, to: supervisor.lowlevel}
  - {from: reference.nodes, to: supervisor.nodes}
  - {from: cooperative_tractor.references, to: supervisor.cooperative_tractor}
  - {from: cooperative_trailer.references, to: supervisor.cooperative_trailer}
  - {from: centralized.references, to: supervisor.centralized}
  - {from: decentralized.references, to: supervisor.decentralized}
  - {from: supervisor.command, to: safe_stop.command}
  - {from: supervisor.status, to: safe_stop.supervision}
  - {from: estimator.estimate, to: safe_stop.estimate}
  - {from: safe_stop.steering, to: supervisor.safe_stop, delayed: true}
  - {from: safe_stop.command, to: actuators.command}
  - {from: supervisor.restart, to: restarter.restart}
  - {from: operator.request, to: supervisor.operator_request}   # accepted operator commands
  - {from: estimator.estimate, to: telemetry.estimate}
  - {from: tractor_gps.fix, to: telemetry.tractor_fix}
  - {from: trailer_gps.fix, to: telemetry.trailer_fix}
  - {from: can_input.sensors, to: telemetry.sensors}
  - {from: lowlevel.state, to: telemetry.lowlevel}
  - {from: actuators.sent, to: telemetry.sent}
  - {from: supervisor.status, to: telemetry.supervisor_status}
  - {from: cooperative_tractor.references, to: telemetry.cooperative_tractor}
  - {from: cooperative_trailer.references, to: telemetry.cooperative_trailer}
  - {from: centralized.references, to: telemetry.centralized}
  - {from: decentralized.references, to: telemetry.decentralized}
  - {from: cooperative_tractor.plan, to: tractor_plan.plan}
  - {from: cooperative_tractor.references, to: tractor_plan.references}
  - {from: cooperative_trailer.plan, to: trailer_plan.plan}
  - {from: cooperative_trailer.references, to: trailer_plan.references}
  - {from: supervisor.events, to: events.supervisor_events}
  - {from: estimator.health, to: estimator_health.in}
  - {from: supervisor.health, to: supervisor_health.in}
  - {from: cooperative_tractor.health, to: controller_health.in}
  - {from: lowlevel.health, to: lowlevel_health.in}
  - {from: telemetry.command, to: command_out.in}
  - {from: telemetry.state, to: state_out.in}
  - {from: telemetry.status, to: status_out.in}
  - {from: tractor_plan.out, to: tractor_plan_out.in}
  - {from: trailer_plan.out, to: trailer_plan_out.in}
  - {from: estimator_health.out, to: estimator_health_out.in}
  - {from: supervisor_health.out, to: supervisor_health_out.in}
  - {from: controller_health.out, to: controller_health_out.in}
  - {from: lowlevel_health.out, to: lowlevel_health_out.in}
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
    - {port: graph.estimator_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.supervisor_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.controller_health, topic: hitch_health_report, qos: telemetry}
    - {port: graph.lowlevel_health, topic: hitch_health_report, qos: telemetry}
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
    tractor: /dev/gps-tractor
    trailer: /dev/gps-trailer
    baud: 115200
    stamp: arrival      # a reader thread stamps each sentence when its bytes arrive (docs/gps.md)
    rate_hz: 20         # what the receivers are configured to send (hitch doctor checks it)
    sentences: [GGA, GST]
    datum: {lat_deg: 50.864, lon_deg: 4.679, height_m: 60}   # the field's local frame origin
  # bitrate, restart_ms and txqueuelen are what deployments/vehicle/80-can0.* set up.
  can: {backend: socketcan, interface: can0, bitrate: 500000, restart_ms: 20, txqueuelen: 16}
# What `hitch doctor --deployment` checks beyond io (docs/deployment.md).
preflight:
  dbc: /usr/local/share/hitch/hitch.dbc
  log_dir: /var/log/hitch
  min_free_disk_mb: 2048
