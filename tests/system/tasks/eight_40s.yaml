# The first 40 s of the Sec. 5.5 eight (matched start, dfl): the real-time serial-vs-emulator
# tracking comparison of tests/system/serial_realtime.sh (the whole eight takes 125 s).
name: eight_40s
description: The first 40 s of the eight, dfl, matched start
initial_pose: [0.0, 0.0, 0.4636476090008061]
steps:
  - label: track the eight for 40 s
    track: {path: eight}
    duration_s: 40
    law: dfl
    params: {kp1: 1, kp2: 1, kd1: 0.7, kd2: 0.7}
