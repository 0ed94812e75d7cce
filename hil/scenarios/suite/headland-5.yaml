# The suite: a headland turn, 20 m into a 180 deg turn of 5 m radius and 20 m back, at 1 m/s.
name: headland-5
seed: 1
speed_mps: 1.0
settle_s: 5
path:
  segments:
    - line: {length_m: 20}
    - arc: {radius_m: 5, angle_deg: 180}
    - line: {length_m: 20}
controller: cooperative
reference: preview
plant:
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  gps_sigma_m: 0.02
supervisor:
  corridor_m: 1.0
