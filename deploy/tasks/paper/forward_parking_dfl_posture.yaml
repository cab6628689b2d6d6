# Sec. 6 baseline as `wmr sim forward_parking --law dfl_posture` runs it: from (-1, -1, 0) to the
# origin, paper gains, a fixed 100 s (no early end at the terminal bounds: the settle time, path
# and saturation times are measured over the whole run). ../forward_parking_dfl_posture.yaml instead ends
# when the terminal bounds hold.
name: forward_parking_dfl_posture
initial_pose: [-1.0, -1.0, 0.0]
steps:
  - label: park at the origin
    posture: [0.0, 0.0, 0.0]
    law: dfl_posture
    params: {kp1: 2, kd1: 3, kp2: 12, kd2: 7}
    duration_s: 100
