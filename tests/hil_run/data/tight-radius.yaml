name: tight-radius
path:
  segments:
    - line: {length_m: 10}
    - arc: {radius_m: 1.5, angle_deg: 90}
