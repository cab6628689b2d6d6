# Sec. 5.5: the eight x_d = sin(t/10), y_d = sin(t/20) from a matched start, one cycle (~125.7 s),
# with the linear design (5.10), gains (5.9) as in the paper (and `wmr sim all`).
# theta(0) = atan2(0.05, 0.1): the consistent heading (docs/PAPER-DECISIONS.md #1).
name: eight_matched_linear
description: Track the Sec. 5.5 eight from a matched start with the linear design (5.10)
initial_pose: [0.0, 0.0, 0.4636476090008061]
steps:
  - label: track the eight
    track: {path: eight}
    law: linear
    params: {zeta: 0.7, b: 10}
