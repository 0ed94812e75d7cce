# The suite: an 8 m headland turn at 1.5 m/s whose arc (20 m to 45 m) is wet soil: heavier slips,
# friction 0.35 and 40 % of the cornering stiffness (the dynamic plant's tyres).
name: soil-patch-curve
seed: 1
speed_mps: 1.5
settle_s: 5
path:
  segments:
    - line: {length_m: 20}
    - arc: {radius_m: 8, angle_deg: 180}
    - line: {length_m: 20}
controller: cooperative
reference: preview
plant:
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  gps_sigma_m: 0.02
  slip_patches:
    - {from_m: 20, to_m: 45, mu: 0.8, kappa: 0.75, eta: 0.8, friction: 0.35, stiffness_scale: 0.4}
supervisor:
  corridor_m: 1.0
