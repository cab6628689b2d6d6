# Sec. 6 baseline as `wmr sim forward_parking --law nonsmooth_tv` runs it: from (-1, -1, 0) to the
# origin, paper gains, a fixed 100 s (no early end at the terminal bounds: the settle time, path
# and saturation times are measured over the whole run). ../forward_parking_nonsmooth_tv.yaml instead ends
# when the terminal bounds hold.
name: forward_parking_nonsmooth_tv
initial_pose: [-1.0, -1.0, 0.0]
steps:
  - label: park at the origin
    posture: [0.0, 0.0, 0.0]
    law: nonsmooth_tv
    params: {period_s: 6, kappa: 0.8, lambda2: 0.4, lambda3: 0.4}
    duration_s: 100
