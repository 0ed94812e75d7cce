# The paper's rates on a 100 Hz base tick: GPS and estimator 20 Hz, controllers 5 Hz (on a
# worker, with the whole period as budget), low-level loops 50 Hz, supervisor every tick.
base_rate_hz: 100
clock: simulated
seed: 7
realtime: {fifo_priority: 80, cpu: 1, lock_memory: true}
rate_groups:
  - {name: every_tick, divisor: 1}
  - {name: low_level_50hz, divisor: 2}
  - {name: sensing_20hz, divisor: 5}
  - {name: control_5hz, divisor: 20, offset: 1}
components:
  - {name: gps, type: tick_source, rate_group: sensing_20hz, budget_ms: 2}
  - {name: estimator, type: noisy_filter, rate_group: sensing_20hz, budget_ms: 5}
  - {name: controller, type: planner, rate_group: control_5hz, budget_ms: 200, worker: true}
  - {name: low_level, type: gain, rate_group: low_level_50hz, budget_ms: 1, parameters: {gain: 2}}
  - {name: supervisor, type: event_sink, rate_group: every_tick, budget_ms: 1, events: true}
connections:
  - {from: gps.out, to: estimator.in, max_age_ms: 100}
  - {from: estimator.out, to: controller.in}
  - {from: estimator.out, to: low_level.in}
