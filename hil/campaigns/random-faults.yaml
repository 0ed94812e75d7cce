# 500 runs of the paper's experiment, each with 1 to 3 faults drawn from every fault kind of the
# HIL interface (docs/hil-interface.md), injected between 10 s and 140 s of the ~175 s drive
# (the vehicle runs at mu v = 0.9 m/s). Ranges reach from faults too small to matter (a 0.1 s
# dropout) to ones that must end in a safe stop (a permanent actuator or estimator failure).
#   hitch campaign run --spec hil/campaigns/random-faults.yaml --out out/campaign/random-faults
# Only unsafe runs keep trace.csv, can.log, the .nmea files and path.csv (keep_logs: failed, the
# default; about 2.7 MB a run with keep_logs: all).
name: random-faults
base: ../scenarios/paper-default.yaml
runs: 500
seed: 7
faults:
  per_run: {min: 1, max: 3}
  kinds:
    - {kind: gps_dropout, at_s: [10, 140], duration_s: [0.1, 10], antenna: [tractor, trailer, both]}
    - {kind: gps_degraded, at_s: [10, 140], duration_s: [1, 20], antenna: [tractor, trailer, both],
       fix: [rtk_float, dgps, single], sigma_m: [0.05, 2]}
    - {kind: gps_jump, at_s: [10, 140], duration_s: [0.2, 3], antenna: [tractor, trailer, both], offset_m: [0.5, 10]}
    - {kind: solver_overrun, at_s: [10, 140], duration_s: [0.2, 10], extra_ms: [50, 1000],
       component: [tractor, trailer, estimator]}
    - {kind: can_loss, at_s: [10, 140], duration_s: [0.1, 5], rate: [0.2, 1],
       message: [all, TractorSteerFb, TrailerSteerFb, HitchAngle, WheelEncoders, TractorSteerCmd, TrailerSteerCmd]}
    - {kind: can_corrupt, at_s: [10, 140], duration_s: [0.5, 5], rate: [0.1, 1],
       message: [all, TractorSteerFb, TrailerSteerFb, HitchAngle, WheelEncoders]}
    - {kind: can_bus_off, at_s: [10, 140], duration_s: [0.05, 2]}
    - {kind: sensor_stuck, at_s: [10, 140], duration_s: [1, 30],
       sensor: [hitch_angle, tractor_steering, trailer_steering, speed]}
    - {kind: sensor_noise, at_s: [10, 140], duration_s: [1, 20], sigma: [0.01, 0.3],
       sensor: [hitch_angle, tractor_steering, trailer_steering, speed]}
    - {kind: nan, at_s: [10, 140], duration_s: [0.2, 5], signal: [hitch_angle, tractor_steering, trailer_steering, speed]}
    - {kind: actuator_stuck, at_s: [10, 140], duration_s: [0.5, 10], actuator: [tractor_steering, trailer_steering]}
    - {kind: component_crash, at_s: [10, 140], component: [estimator, tractor, trailer, lowlevel]}
