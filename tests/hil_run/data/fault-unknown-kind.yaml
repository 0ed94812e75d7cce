name: fault-unknown-kind
faults:
  - {kind: gps_dropout, at_s: 3, antenna: tractor}
  - kind: meteor_strike
    at_s: 5
