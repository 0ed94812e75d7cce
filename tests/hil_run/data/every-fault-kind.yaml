# The faults example of docs/hil-interface.md, verbatim: every kind, every field.
name: every-fault-kind
path:
  segments:
    - line: {length_m: 20}
supervisor:
  corridor_m: 1.0
faults:
  - {kind: gps_dropout, at_s: 30, duration_s: 3, antenna: tractor}
  - {kind: gps_degraded, at_s: 30, duration_s: 5, antenna: both, fix: rtk_float, sigma_m: 0.3}
  - {kind: gps_jump, at_s: 40, duration_s: 1, antenna: tractor, offset_m: 5}
  - {kind: solver_overrun, at_s: 50, duration_s: 4, component: tractor, extra_ms: 300}
  - {kind: can_loss, at_s: 60, duration_s: 2, message: all, rate: 1.0}
  - {kind: can_corrupt, at_s: 60, duration_s: 2, message: all, rate: 0.5}
  - {kind: can_bus_off, at_s: 70, duration_s: 1}
  - {kind: sensor_stuck, at_s: 80, sensor: hitch_angle}
  - {kind: sensor_noise, at_s: 80, duration_s: 5, sensor: speed, sigma: 0.5}
  - {kind: nan, at_s: 90, signal: speed}
  - {kind: actuator_stuck, at_s: 95, actuator: trailer_steering}
  - {kind: component_crash, at_s: 100, component: estimator}
