# Nine robots parking at the origin with the polar law (Sec. 6.3) from a 3 x 3 grid of starts
# (docs/FLEET.md): one task file, each robot's start given here. Task paths are relative to this
# file. Run: tools/wmr run --fleet deploy/fleets/parking_grid.yaml [--mode realtime], or
# tools/wmr launch deploy/deployments/local_fleet.yaml.
fleet: grid
description: forward parking with the polar law from nine starts
robots:
  - {name: g00, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.5, -1.5, 0]}
  - {name: g01, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.5, -1.0, 0]}
  - {name: g02, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.5, -0.5, 0]}
  - {name: g10, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.0, -1.5, 0]}
  - {name: g11, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.0, -1.0, 0]}
  - {name: g12, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-1.0, -0.5, 0]}
  - {name: g20, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-0.5, -1.5, 0]}
  - {name: g21, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-0.5, -1.0, 0]}
  - {name: g22, task: ../tasks/forward_parking_polar.yaml, initial_pose: [-0.5, -0.5, 0]}
