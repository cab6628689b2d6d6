# Sec. 6.4 as `wmr sim parallel_parking --law dfl_posture` runs it: from (0, -1, 0) (in Q*)
# backward to the via point q_v = (-1, -0.6, 0) with xi(0) = -v_max until within 5 cm, then the
# compensator reset to xi = +v_max and forward to the goal for a fixed 60 s
# (../parallel_parking_dfl.yaml instead ends when the terminal bounds hold).
name: parallel_parking_dfl_posture
initial_pose: [0.0, -1.0, 0.0]
steps:
  - label: backward to q_v
    posture: [-1.0, -0.6, 0.0]
    law: dfl_posture
    params: {kp1: 2, kd1: 3, kp2: 12, kd2: 7}
    xi0: -0.3
    until: {distance_m: 0.05}
    timeout_s: 30
  - label: forward to the goal
    posture: [0.0, 0.0, 0.0]
    law: dfl_posture
    params: {kp1: 2, kd1: 3, kp2: 12, kd2: 7}
    xi0: 0.3
    duration_s: 60
