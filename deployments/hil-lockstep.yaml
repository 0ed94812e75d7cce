# The vehicle graph in a lockstep HIL run (hitch hil run, hitch demo, hitch campaign run): the
# HIL sets the simulated clock before each tick and adds simulated execution time for its
# solver_overrun faults, so the same scenario and seed give the same trace. The devices (the
# receivers' pseudo-terminals and the in-process CAN bus) and the mission come from the HIL.
#
# Latency: the estimator and the controllers publish on completion, so a result within its
# budget is published at its release time plus its execution time, which in lockstep is zero
# unless a fault adds some: the fixes of 5k+3 reach the estimate, the control sample of 20k+3
# runs on it and its references are sent in that tick. Past the budget (100 ms controllers,
# 25 ms estimator) the result is discarded and the runtime reports the overrun.
base_rate_hz: 100
clock: simulated
seed: 1
rate_groups:
  - {name: every_tick, divisor: 1}                # drivers, low-level loops, supervisor, actuators
  - {name: estimator_20hz, divisor: 5, offset: 3}  # the receivers' epochs arrive at 5k + 3
  - {name: control_5hz, divisor: 20, offset: 3}   # paper section 4: one NMPC sample per 0.2 s
components:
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
  - {name: supervisor, type: vehicle_supervisor, rate_group: every_tick, budget_ms: 2, events: true}
  - {name: safe_stop, type: safe_stop, rate_group: every_tick, budget_ms: 1}  # the stop's commands, after the supervisor's step
  - {name: restarter, type: controller_restarter, rate_group: every_tick, budget_ms: 1}  # applies the supervisor's restarts
  - {name: actuators, type: actuator_output, rate_group: every_tick, budget_ms: 1}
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
