# A fleet of six robots, a mix of the paper's laws, each with its own task file (docs/FLEET.md).
# Every component of the fleet deployment is given this file: `tools/wmr run --fleet
# deploy/fleets/mixed.yaml`. Task paths are relative to this file.
fleet: mixed
description: the parking and eight experiments of Sec. 5-6 side by side
robots:
  - {name: park_dfl,   task: ../tasks/parallel_parking_dfl.yaml}
  - {name: park_polar,  task: ../tasks/parallel_parking_polar.yaml}
  - {name: fwd_polar,   task: ../tasks/forward_parking_polar.yaml}
  - {name: fwd_smooth,  task: ../tasks/forward_parking_smooth_tv.yaml}
  - {name: eight,       task: ../tasks/eight_matched.yaml}
  - {name: eight_off,   task: ../tasks/eight_offset.yaml}
