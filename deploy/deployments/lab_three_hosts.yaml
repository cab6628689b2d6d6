# The six processes of one robot on three machines of a lab LAN: the robot's own PC (the serial
# driver to the boards), a desk machine with the control loop, a third with the supervisor and the
# recorder. Start each host's part on its machine (or with deploy/systemd/wmr-host@.service):
#   tools/wmr launch deploy/deployments/lab_three_hosts.yaml --host robot_pc
#   tools/wmr launch deploy/deployments/lab_three_hosts.yaml --host desk
#   tools/wmr launch deploy/deployments/lab_three_hosts.yaml --host ops
# The supervisor starts the task once it has discovered every component. DDS is generated from
# this file: unicast to the three addresses, no multicast, each participant bound to its host's
# address (tools/wmr launch FILE --host NAME --print-dds fastdds shows it). Change the addresses
# to your machines'. To try it on one machine, in network namespaces:
#   tools/wmr netns up lab --deployment deploy/deployments/lab_three_hosts.yaml
#   tools/wmr launch deploy/deployments/lab_three_hosts.yaml --netns lab
#   tools/wmr netns down lab
name: lab_three_hosts
domain: 133
backend: fastdds
grace_s: 3
hosts:
  - {name: robot_pc, address: 10.77.0.1}
  - {name: desk, address: 10.77.0.2}
  - {name: ops, address: 10.77.0.3}
components:
  - name: recorder
    host: ops
    executable: wmr-recorder
    args: [--mode, realtime, --profile, supermario, --out, recordings/,
           --deployment, lab_three_hosts,
           --task-file, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: odometry
    host: desk
    executable: wmr-odometry
    args: [--mode, realtime, --profile, supermario,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: planner
    host: desk
    executable: wmr-planner
    args: [--mode, realtime, --profile, supermario]
  - name: controller
    host: desk
    executable: wmr-controller
    ok_exit: [0, 1]
    args: [--mode, realtime, --profile, supermario,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
  - name: supervisor
    host: ops
    executable: wmr-supervisor
    args: [--mode, realtime, --profile, supermario,
           "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
    exit_with: true
  - name: robot
    host: robot_pc
    executable: wmr-robot
    args: [--mode, realtime, --profile, supermario, --driver, emulator,
           --initial-pose-from, "${WMR_DEPLOYMENT_DIR}/../tasks/forward_parking_dfl_posture.yaml"]
