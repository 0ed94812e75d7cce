# The suite: the paper path at 1 m/s on a field with a 10 deg cross slope (it falls to the left of
# the first row's heading, so to the right on the second row). Only the dynamic plant has forces:
# on the kinematic plant this is the level paper path.
name: cross-slope-10
seed: 1
speed_mps: 1.0
settle_s: 5
path:
  preset: paper
controller: cooperative
reference: preview
plant:
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  gps_sigma_m: 0.02
  slope_deg: 10
supervisor:
  corridor_m: 1.0
