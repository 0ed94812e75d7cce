# The standby supervisor on the vehicle (hitch-standby.service): hitch-dds.yaml with the
# vehicle's own CAN access (socketcan on can0) and its paths under /etc/hitch and /var/log/hitch.
# Domain 0, partition "hitch"; change both per vehicle or cell (docs/security.md).
dds:
  domain_id: 0
  partition: hitch
  qos:
    # The controller's commands: the supervisor requests a 250 ms deadline (5 Hz samples, one
    # may be late) and a 300 ms lease, so a dead or silent controller is seen within 300 ms.
    controller: {reliability: reliable, depth: 1, deadline_s: 0.25, liveliness: automatic, lease_s: 0.3}
    # Plans are only worth having for the sample they were made for.
    plan: {reliability: reliable, depth: 1, lifespan_s: 0.4}
    telemetry: {reliability: best_effort, depth: 1, lifespan_s: 1.0}
    status: {reliability: reliable, depth: 1, durability: transient_local}
    stream: {reliability: reliable, history: keep_all}
  publish:
    - {port: controller.command, topic: hitch_control_command, qos: controller}
    - {port: controller.state, topic: hitch_vehicle_state, qos: telemetry}
    - {port: controller.health, topic: hitch_health_report, qos: telemetry}
    - {port: tractor.plan, topic: hitch_plan_tractor, qos: plan}
    - {port: trailer.plan, topic: hitch_plan_trailer, qos: plan}
    # The standby supervisor's status has a topic of its own (the graph's is
    # hitch_supervisor_status, graph.status in the vehicle graph's deployment), so that DDS
    # access control lets only each one's identity write it.
    - {port: supervisor.status, topic: hitch_standby_status, qos: status}
    - {port: supervisor.events, topic: hitch_event, qos: stream}
    - {port: operator.command, topic: hitch_operator_command, qos: stream}
  subscribe:
    - {port: trailer.tractor_plan, topic: hitch_plan_tractor, qos: plan}
    - {port: tractor.trailer_plan, topic: hitch_plan_trailer, qos: plan}
    - {port: supervisor.controller_command, topic: hitch_control_command, qos: controller}
    - {port: supervisor.operator_command, topic: hitch_operator_command, qos: stream}
    - {port: operator.events, topic: hitch_event, qos: stream}
    - {port: monitor.state, topic: hitch_vehicle_state, qos: telemetry}
    - {port: monitor.command, topic: hitch_control_command, qos: controller}
    - {port: monitor.status, topic: hitch_supervisor_status, qos: status}
    - {port: monitor.standby_status, topic: hitch_standby_status, qos: status}
    - {port: monitor.health, topic: hitch_health_report, qos: telemetry}
    - {port: monitor.events, topic: hitch_event, qos: stream}

# The supervisor process's own CAN access: its own socket on can0, beside the graph's.
supervisor:
  can: {transport: socketcan, interface: can0}
  dbc: /usr/local/share/hitch/hitch.dbc
  key_file: /etc/hitch/operator.key
  log: /var/log/hitch/standby/supervisor.log
  nominal_mode: COOPERATIVE
  loop_period_s: 0.01
  status_period_s: 0.1
  command_max_age_s: 10
