# Sec. 6 baseline as `wmr sim forward_parking --law smooth_tv` runs it: from (-1, -1, 0) to the
# origin, paper gains, a fixed 100 s (no early end at the terminal bounds: the settle time, path
# and saturation times are measured over the whole run). ../forward_parking_smooth_tv.yaml instead ends
# when the terminal bounds hold.
name: forward_parking_smooth_tv
initial_pose: [-1.0, -1.0, 0.0]
steps:
  - label: park at the origin
    posture: [0.0, 0.0, 0.0]
    law: smooth_tv
    params: {k1: 0.5, k2bar: 2, k3: 1, k4: 1, k5: 50}
    duration_s: 100
