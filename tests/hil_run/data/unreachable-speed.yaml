name: unreachable-speed
speed_mps: 3.0
