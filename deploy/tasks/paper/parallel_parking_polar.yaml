# Sec. 6.3 as `wmr sim parallel_parking --law polar` runs it: from (0, -1.5, 0) to the origin with
# the polar-coordinates law, paper gains, a fixed 60 s (../parallel_parking_polar.yaml instead ends
# when the terminal bounds hold).
name: parallel_parking_polar
initial_pose: [0.0, -1.5, 0.0]
steps:
  - label: park at the origin
    posture: [0.0, 0.0, 0.0]
    law: polar
    params: {k1: 1, k2: 3, k3: 2}
    duration_s: 60
