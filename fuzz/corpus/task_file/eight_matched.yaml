# Sec. 5.5: the eight x_d = sin(t/10), y_d = sin(t/20), started on the reference, one cycle (~125.7 s).
# theta(0) = atan2(0.05, 0.1): the consistent heading (docs/PAPER-DECISIONS.md #1).
name: eight_matched
description: Track the Sec. 5.5 eight from a matched start with dynamic feedback linearisation
initial_pose: [0.0, 0.0, 0.4636476090008061]
steps:
  - label: track the eight
    track: {path: eight}
    law: dfl
    params: {kp1: 1, kp2: 1, kd1: 0.7, kd2: 0.7}
