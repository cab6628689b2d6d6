# As local_lockstep.yaml, but a MIXED deployment: the robot on Cyclone DDS, the rest on Fast DDS
# (the IDL types are @final XCDR1, so both vendors talk). The six processes, in lockstep (the robot emulator is the time source):
# the eight of Sec. 5.5 with the dfl law. Run from anywhere:
#   tools/wmr launch deploy/deployments/local_mixed.yaml [--domain N]
# ${WMR_DEPLOYMENT_DIR} is the folder of this file (set by wmr-launch). The recording goes to
# ./recordings/local_mixed-<UTC time>.db. Ctrl-C stops everything; the supervisor's exit code is the result.
name: local_mixed
domain: 131
backend: fastdds
grace_s: 3
components:
  - name: recorder
    executable: wmr-recorder
    args: [--mode, lockstep, --out, recordings/, --deployment, local_mixed,
           --task-file, "${WMR_DEPLOYMENT_DIR}/../tasks/eight_matched.yaml"]
  - name: odometry
    executable: wmr-odometry
    args: [--mode, lockstep, --initial-pose, "0,0,0"]
  - name: planner
    executable: wmr-planner
    args: [--mode, lockstep]
  - name: controller
    executable: wmr-controller
    ok_exit: [0, 1]  # 1: a step failed (the supervisor's exit code says so)
    args: [--mode, lockstep, --initial-pose, "0,0,0"]
  - name: supervisor
    executable: wmr-supervisor
    args: [--mode, lockstep, "${WMR_DEPLOYMENT_DIR}/../tasks/eight_matched.yaml"]
    exit_with: true
  - name: robot
    executable: wmr-robot
    backend: cyclonedds
    # starts when the clock has 3 readers (controller, planner, recorder), the encoders 2
    args: [--mode, lockstep, --driver, emulator, --initial-pose, "0,0,0",
           --wait-for, "3", --wait-for-encoders, "2"]
