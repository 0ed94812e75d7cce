# The suite (hil/campaigns/suite.yaml): the paper's field-row path at 0.5 m/s, the slips and the
# heavier-slip patch on the first curve of paper-default.yaml, RTK noise 2 cm.
name: paper-0.5
seed: 1
speed_mps: 0.5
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
  slip_patches:
    - {from_m: 40, to_m: 60, mu: 0.8, kappa: 0.75, eta: 0.8}
supervisor:
  corridor_m: 1.0
