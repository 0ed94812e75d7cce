# The suite: paper-3.yaml (the paper's path at 3 m/s, its slips and slip patch) with the trailer
# loaded, where the drawbar's push on the tractor is the largest of the suite. A 400 kg trailer
# carrying 1.2 t (compact-tractor farm trailers carry 1 to 4 t: load-capacity.com, "Tractor trolley
# weight capacity"), loaded with 13.6 % of its weight on the drawbar (the usual 10 to 15 % tongue
# share: compacttractorreview.com, "Trailer for tractor"); its yaw inertia keeps the unloaded
# trailer's 0.63 m radius of gyration. Only the dynamic plant has masses: on the kinematic plant
# this is paper-3. docs/results.md, "Where the coupling matters".
name: paper-3-loaded
seed: 1
speed_mps: 3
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
  drive: {speed_at_full_valve_mps: 3.5}
  dynamics:
    trailer_mass_kg: 1600
    trailer_cg_ahead_of_axle_m: 0.15
    trailer_yaw_inertia_kg_m2: 640
supervisor:
  corridor_m: 1.0
