name: fault-field-of-another-kind
faults:
  - {kind: gps_dropout, at_s: 3, duration_s: 1, antenna: tractor}
  - {kind: solver_overrun, at_s: 5, component: tractor, extra_ms: 300, antenna: both}
