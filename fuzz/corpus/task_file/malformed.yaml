# Malformed on purpose: line 8 gives a gain that is not a number.
name: malformed
initial_pose: [0.0, 0.0, 0.0]
steps:
  - label: park
    posture: [1.0, 0.0, 0.0]
    law: polar
    params: {k1: fast}
    duration_s: 3
