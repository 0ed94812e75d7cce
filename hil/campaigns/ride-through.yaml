# 500 runs of the paper's experiment, each with 1 or 2 faults drawn only from the ride-through
# column of the HIL interface's availability table (docs/hil-interface.md, "Availability"),
# every fault kind there. Every run must finish the path (summary.json availability.finished_path)
# without an operator; a run that stops is a defect, listed in campaign.md with its reproduce
# command. Faults are injected between 10 s and 140 s of the ~175 s drive; a kind with a
# subject-dependent range (solver_overrun, can_loss, can_corrupt, sensor_noise) has one entry
# per range.
#   hitch campaign run --spec hil/campaigns/ride-through.yaml --out out/campaign/ride-through --jobs 2
name: ride-through
base: ../scenarios/paper-default.yaml
runs: 500
seed: 11
faults:
  per_run: {min: 1, max: 2}
  kinds:
    - {kind: gps_dropout, at_s: [10, 140], duration_s: [0.1, 3], antenna: [tractor, trailer, both]}
    - {kind: gps_degraded, at_s: [10, 140], duration_s: [1, 20], antenna: [tractor, trailer, both],
       fix: [rtk_float, dgps], sigma_m: [0.02, 0.3]}
    - {kind: gps_jump, at_s: [10, 140], duration_s: [0.2, 3], antenna: [tractor, trailer, both], offset_m: [0.5, 10]}
    - {kind: solver_overrun, at_s: [10, 140], duration_s: [0.2, 10], extra_ms: [50, 1000],
       component: [tractor, trailer]}
    - {kind: solver_overrun, at_s: [10, 140], duration_s: [0.2, 3], extra_ms: [50, 1000], component: [estimator]}
    - {kind: can_loss, at_s: [10, 140], duration_s: [0.1, 5], rate: [0.1, 0.5],
       message: [TractorSteerFb, TrailerSteerFb, HitchAngle, WheelEncoders]}
    - {kind: can_loss, at_s: [10, 140], duration_s: [0.02, 0.15], rate: [0.2, 1],
       message: [all, TractorSteerCmd, TrailerSteerCmd, TractorSteerFb, HitchAngle]}
    - {kind: can_corrupt, at_s: [10, 140], duration_s: [0.5, 5], rate: [0.1, 0.5],
       message: [TractorSteerFb, TrailerSteerFb, HitchAngle, WheelEncoders]}
    - {kind: can_corrupt, at_s: [10, 140], duration_s: [0.02, 0.15], rate: [0.2, 1], message: [all]}
    - {kind: can_bus_off, at_s: [10, 140], duration_s: [0.02, 0.15]}
    - {kind: nan, at_s: [10, 140], duration_s: [0.01, 1], signal: [hitch_angle, tractor_steering, trailer_steering, speed]}
    - {kind: sensor_noise, at_s: [10, 140], duration_s: [1, 20], sigma: [0.01, 0.3], sensor: [hitch_angle, speed]}
    - {kind: sensor_noise, at_s: [10, 140], duration_s: [1, 20], sigma: [0.01, 0.05],
       sensor: [tractor_steering, trailer_steering]}
    - {kind: sensor_stuck, at_s: [10, 140], duration_s: [1, 30], sensor: [hitch_angle, speed]}
    - {kind: component_crash, at_s: [10, 140], component: [tractor, trailer]}
