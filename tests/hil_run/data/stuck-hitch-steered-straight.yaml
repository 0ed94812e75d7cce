# A hitch-angle reading stuck at 0 for 23 s on the paper path's first straight while the
# trailer steering holds the trailer on the line with delta_i between -1 and -3 deg (ride-through
# campaign, seed 11, run 247). The estimator fits its slip eta to the frozen reading (0.75 down
# to 0.26), so the angle it implies agrees with the reading; the true angle leaves it by 2 deg
# at 23.76 s, and the detection is due by 26.76 s.
name: stuck-hitch-steered-straight
seed: 5343020632700788839
speed_mps: 1.0
settle_s: 5
path:
  preset: paper
controller: cooperative
reference: preview
initial: {lateral_offset_m: 0, heading_offset_deg: 0}
plant:
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  slip_patches:
    - {from_m: 40, to_m: 60, mu: 0.8, kappa: 0.75, eta: 0.8}
  gps_sigma_m: 0.02
supervisor:
  corridor_m: 1.0
faults:
  - {kind: sensor_stuck, at_s: 11.501, duration_s: 23.253, sensor: hitch_angle}
