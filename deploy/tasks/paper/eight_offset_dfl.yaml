# Sec. 5.5, second set: the eight from q(0) = (0.2, -0.3, pi/3) with dynamic feedback
# linearisation (5.15)+(5.18), k_p1 = k_p2 = 1, k_d1 = k_d2 = 0.7 (the paper's, `wmr sim all`'s).
name: eight_offset_dfl
description: Asymptotic tracking of the eight from an offset start (dynamic feedback linearisation)
initial_pose: [0.2, -0.3, 1.0471975511965976]
steps:
  - label: track the eight
    track: {path: eight}
    law: dfl
    params: {kp1: 1, kp2: 1, kd1: 0.7, kd2: 0.7}
