# The suite: an S-bend, a 90 deg left and a 90 deg right turn of 8 m radius without a straight
# between them, at 1.5 m/s: the curvature reverses under the trailer.
name: s-bend
seed: 1
speed_mps: 1.5
settle_s: 5
path:
  segments:
    - line: {length_m: 15}
    - arc: {radius_m: 8, angle_deg: 90}
    - arc: {radius_m: 8, angle_deg: -90}
    - line: {length_m: 15}
controller: cooperative
reference: preview
plant:
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  gps_sigma_m: 0.02
supervisor:
  corridor_m: 1.0
