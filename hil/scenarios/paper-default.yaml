# The paper's experiment (Kayacan et al. 2014, section 4) as a HIL scenario: the field-row path
# at 1 m/s, cooperative distributed NMPC with the preview reference, true slips that differ from
# the estimator's initial guess (no slip, 1.0), a patch of heavier slip on the first curve, RTK noise 2 cm.
name: paper-default
seed: 1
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
