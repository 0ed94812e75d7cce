# A short real-time drive for the end-to-end tests: the paper's path (its first straight is
# 50 m; the run covers the first few metres), 1 m/s, no faults. 12 s of wall time: the graph
# drives for about 5 s, is killed, and the standby supervisor's stop must bring the vehicle to
# rest well before the end.
name: system-short-drive
seed: 3
speed_mps: 1.0
settle_s: 0
duration_s: 12
path:
  preset: paper
controller: cooperative
reference: preview
initial: {lateral_offset_m: 0, heading_offset_deg: 0}
plant:
  mu: 0.9
  kappa: 0.9
  eta: 0.9
  gps_sigma_m: 0.02
supervisor:
  corridor_m: 1.0
