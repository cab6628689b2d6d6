# Sec. 5.5, second set, as `wmr sim eight_offset --law linear` runs it: the eight from q(0) = (0.2, -0.3, pi/3).
name: eight_offset_linear
description: Asymptotic tracking of the eight from an offset start (linear design, (5.10))
initial_pose: [0.2, -0.3, 1.0471975511965976]
steps:
  - label: track the eight
    track: {path: eight}
    law: linear
    params: {zeta: 0.7, b: 10}
