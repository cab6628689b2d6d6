# One period of standing still: a run that is almost only discovery (tools/bench/netns.sh
# measures discovery traffic with it).
name: wait_one_period
initial_pose: [0.0, 0.0, 0.0]
steps:
  - wait: 0.05
