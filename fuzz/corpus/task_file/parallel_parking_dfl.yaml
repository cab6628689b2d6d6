# Sec. 6.4: parallel parking from (0, -1, 0), which lies in Q* (x = 0, cos(theta) >= 0): backward to
# the via point q_v = (-1, -0.6, 0) with xi(0) = -v_max, then reset the compensator to xi = +v_max
# and go forward to the goal. At most one backup maneuver.
name: parallel_parking_dfl
initial_pose: [0.0, -1.0, 0.0]
steps:
  - label: backward to the via point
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
    until: {terminal_bounds: true}
    timeout_s: 60
