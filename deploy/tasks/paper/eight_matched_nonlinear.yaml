# Sec. 5.5: the eight from a matched start, one cycle, with the nonlinear design (5.12), the same
# gains as the linear one (the paper's, and `wmr sim all`'s).
name: eight_matched_nonlinear
description: Track the Sec. 5.5 eight from a matched start with the nonlinear design (5.12)
initial_pose: [0.0, 0.0, 0.4636476090008061]
steps:
  - label: track the eight
    track: {path: eight}
    law: nonlinear
    params: {zeta: 0.7, b: 10}
