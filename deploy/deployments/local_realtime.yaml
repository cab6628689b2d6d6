# The six processes of one robot on this host, in real time (20 Hz on each process's monotonic
# clock): forward parking with the DFL posture law, the emulated SuperMARIO behind its radio model.
#   tools/wmr launch deploy/deployments/local_realtime.yaml [--domain N]
# ${WMR_DEPLOYMENT_DIR} is the folder of this file (set by wmr-launch). The recording goes to
# ./recordings/local_realtime-<UTC time>.db. Ctrl-C stops everything; the supervisor's exit code is
# the result. local_serial.yaml is this file with the real driver on a serial line instead.
name: local_realtime
domain: 132
backend: fastdds
grace_s: 3
components:
  - name: recorder
    executable: wmr-recorder
    args: [--mode, realtime, --profile, supermario, --out, recordings/,
           --deployment, local_realtime,
           --task-file, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: odometry
    executable: wmr-odometry
    args: [--mode, realtime, --profile, supermario,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: planner
    executable: wmr-planner
    args: [--mode, realtime, --profile, supermario]
  - name: controller
    executable: wmr-controller
    ok_exit: [0, 1]  # 1: a step failed (the supervisor's exit code says so)
    args: [--mode, realtime, --profile, supermario,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: supervisor
    executable: wmr-supervisor
    args: [--mode, realtime, --profile, supermario,
           "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
    exit_with: true
  - name: robot
    executable: wmr-robot
    args: [--mode, realtime, --profile, supermario, --driver, emulator,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
