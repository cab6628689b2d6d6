# Sec. 6 baseline as `wmr sim forward_parking --law polar` runs it: from (-1, -1, 0) to the
# origin, paper gains, a fixed 100 s (no early end at the terminal bounds: the settle time, path
# and saturation times are measured over the whole run). ../forward_parking_polar.yaml instead ends
# when the terminal bounds hold.
name: forward_parking_polar
initial_pose: [-1.0, -1.0, 0.0]
steps:
  - label: park at the origin
    posture: [0.0, 0.0, 0.0]
    law: polar
    params: {k1: 1, k2: 3, k3: 2}
    duration_s: 100
