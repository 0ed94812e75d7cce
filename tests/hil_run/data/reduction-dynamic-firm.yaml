# The dynamic half of the reduction check (plant_reduction_check.py): suite/paper-0.5.yaml on the dynamic plant on
# firm, high-friction ground (friction 1, three times the default cornering stiffness everywhere).
name: reduction-dynamic-firm
seed: 1
speed_mps: 0.5
settle_s: 5
path:
  preset: paper
controller: cooperative
# The check compares the plants: the cooperative tractor predicts with eq. (1) alone, so that its
# model carries no drawbar reaction that one plant has and the other has not.
cooperative_tractor_model: kinematic
reference: preview
plant:
  model: dynamic
  tyres: {friction: 1.0}
  mu: 0.9
  kappa: 0.85
  eta: 0.9
  gps_sigma_m: 0.02
  slip_patches:
    - {from_m: 0, to_m: 40, stiffness_scale: 3, friction: 1.0}
    - {from_m: 40, to_m: 60, mu: 0.8, kappa: 0.75, eta: 0.8, stiffness_scale: 3, friction: 1.0}
    - {from_m: 60, to_m: 400, stiffness_scale: 3, friction: 1.0}
supervisor:
  corridor_m: 1.0
