# local_realtime.yaml with the real driver: the robot process drives wheel boards over a serial
# line (docs/DRIVERS.md). Here the boards are wmr-board on a pty reached through ./wmr-board.tty;
# on a real robot delete the board entry and give the robot --device /dev/ttyUSB0 (RUNNING.md).
#   tools/wmr launch deploy/deployments/local_serial.yaml [--domain N]
# ${WMR_DEPLOYMENT_DIR} is the folder of this file (set by wmr-launch). The recording goes to
# ./recordings/local_serial-<UTC time>.db. Ctrl-C stops everything; the supervisor's exit code is
# the result. It differs from local_realtime.yaml only in the board entry and the robot's driver.
name: local_serial
domain: 132
backend: fastdds
grace_s: 3
components:
  - name: board
    executable: wmr-board
    participant: false  # no DDS: the supervisor does not wait for it
    args: [--link, wmr-board.tty, --profile, supermario,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: recorder
    executable: wmr-recorder
    args: [--mode, realtime, --profile, supermario, --out, recordings/,
           --deployment, local_serial,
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
    args: [--mode, realtime, --profile, supermario, --driver, serial, --device, wmr-board.tty,
           --reconnect,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
