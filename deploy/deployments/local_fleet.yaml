# A fleet on this host, in real time (docs/FLEET.md): the nine robots of deploy/fleets/
# parking_grid.yaml, each parking from its own start, served by one robot process and one control
# process (odometry, planner and controller composed: intra-process delivery).
#   tools/wmr launch deploy/deployments/local_fleet.yaml [--domain N]
# ${WMR_DEPLOYMENT_DIR} is the folder of this file (set by wmr-launch). The recording goes to
# ./recordings/local_fleet-<UTC time>.db. Ctrl-C stops everything; the supervisor's exit code is
# the result (0: every robot parked).
name: local_fleet
domain: 134
backend: fastdds
grace_s: 3
components:
  - name: recorder
    executable: wmr-recorder
    args: [--mode, realtime, --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml",
           --out, recordings/, --deployment, local_fleet]
  - name: odometry
    executable: wmr-odometry
    process: control
    args: [--mode, realtime, --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml"]
  - name: planner
    executable: wmr-planner
    process: control
    args: [--mode, realtime, --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml"]
  - name: controller
    executable: wmr-controller
    process: control
    ok_exit: [0, 1]  # 1: a step failed (the supervisor's exit code says so)
    args: [--mode, realtime, --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml"]
  - name: supervisor
    executable: wmr-supervisor
    args: [--mode, realtime, --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml"]
    exit_with: true
  - name: robot
    executable: wmr-robot
    args: [--mode, realtime, --driver, emulator,
           --fleet, "${WMR_DEPLOYMENT_DIR}/../fleets/parking_grid.yaml"]
