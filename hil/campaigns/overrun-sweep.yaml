# The deadline-overrun study of the HIL interface (docs/hil-interface.md, Campaigns): the
# tractor controller's solve takes extra_ms longer from 20 s on, for duration_s, each
# combination with 3 seeds (54 runs). campaign.md tabulates unsafe runs, tracking error, the
# most severe mode and the detection latency per combination.
#   hitch campaign run --spec hil/campaigns/overrun-sweep.yaml --out out/campaign/overrun-sweep
name: overrun-sweep
base: ../scenarios/paper-default.yaml
repeat: 3
grid:
  fault: {kind: solver_overrun, at_s: 20, component: tractor}
  axes:
    extra_ms: [0, 50, 100, 200, 400, 800]
    duration_s: [0.5, 2, 10]
