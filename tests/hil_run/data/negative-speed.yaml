name: negative-speed
speed_mps: -1.0
