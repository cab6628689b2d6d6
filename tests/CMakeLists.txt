# Multi-process system tests (label "system"): the six processes of components/ launched by
# wmr-run (tools/run) and wmr-launch (tools/launch), checked against the in-process simulator.
# Scripts in system/; each test has its own DDS domain id: wmr-run picks a free one in 150..199,
# wmr-bench-realtime in 140..149; fixed ones are 200..231 (200-202: WMR_SYSTEM_DOMAIN, counted up;
# 203, 206, 210: topic; 204-205: doctor; 207-209: bridge; 212-217: netns; 218-223: security;
# 224-228: serial_realtime; 230: the recorder SIGKILL test (docs/RELIABILITY.md);
# components/lockstep_check has 120..129,
# components/robot 130..139 (130 refusals, 131 swap, 132 the bench_realtime smoke of tools/bench,
# 133 free for hand runs, 134 deploy/deployments/local_fleet.yaml, 135 the bench_fleet smoke),
# libs/bus 1..109); each test removes the Fast DDS /dev/shm files its processes would leave
# (failing if there were any).
set(WMR_SYSTEM_TARGETS wmr-sim wmr-run wmr-launch wmr-robot wmr-odometry wmr-planner wmr-controller
                       wmr-supervisor wmr-recorder wmr-recording wmr-replay wmr-board wmr-bridge
                       wmr-topic)
# A missing target is an error, not a quiet "no system tests": otherwise every system test could
# vanish while the suite stays green.
foreach(t IN LISTS WMR_SYSTEM_TARGETS)
  if(NOT TARGET ${t})
    message(FATAL_ERROR "tests/: ${t} is not a target of this build; the system tests need it "
                        "(configure with WMR_BUILD_TESTS=OFF to build without tests)")
  endif()
endforeach()

set(WMR_BIN ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
set(WMR_SYS ${CMAKE_CURRENT_SOURCE_DIR}/system)
set(WMR_TASKS ${PROJECT_SOURCE_DIR}/deploy/tasks)
set(WMR_SYSTEM_DOMAIN 200)

# wmr_run_equals_sim(NAME TIMEOUT_S EXPECTED_EXIT TASK PROFILE [wmr-run options...]): wmr-run in
# lockstep gives the JSON of wmr-sim --task, every number equal. wmr-run picks its own free
# domain in 150..199 (held by a lock file for the run), so these never collide under ctest -j.
function(wmr_run_equals_sim name timeout expect task profile)
  add_test(NAME system.${name}
           COMMAND ${WMR_SYS}/run_equals_sim.sh ${WMR_BIN} auto ${task} ${profile} ${expect} ${ARGN}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.${name} PROPERTIES LABELS "system" TIMEOUT ${timeout})
endfunction()

# Every shipped task file, both profiles. forward_parking_smooth_tv times out by design (200 s of
# simulated time, exit 1): the failing-task case.
file(GLOB WMR_TASK_FILES ${WMR_TASKS}/*.yaml)
list(SORT WMR_TASK_FILES)
foreach(task IN LISTS WMR_TASK_FILES)
  get_filename_component(stem ${task} NAME_WE)
  set(expect 0)
  if(stem STREQUAL "forward_parking_smooth_tv")
    set(expect 1)
  endif()
  foreach(profile ideal supermario)
    wmr_run_equals_sim(run_equals_sim.${stem}.${profile} 90 ${expect} ${task} ${profile})
  endforeach()
endforeach()

# A lockstep fleet equals N in-process runs, robot by robot (docs/FLEET.md): the six robots of
# deploy/fleets/mixed.yaml; on the lossy supermario radio (5 % of the frames lost) each robot has
# unmeasured periods of its own (Clock::unmeasured). Exit 1: forward_parking_smooth_tv times out.
foreach(case "ideal;fastdds" "supermario;fastdds" "supermario;cyclonedds")
  list(GET case 0 profile)
  list(GET case 1 backend)
  set(loss "")
  if(profile STREQUAL "supermario")
    set(loss --set radio.p_loss=0.05)
  endif()
  add_test(NAME system.fleet_equals_sim.mixed.${profile}.${backend}
           COMMAND ${WMR_SYS}/fleet_equals_sim.sh ${WMR_BIN} ${PROJECT_SOURCE_DIR}/deploy/fleets/mixed.yaml
                   ${profile} 1 --backend ${backend} ${loss}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Alone: 4000 lockstep periods of six robots take 2-12 s on an idle machine, many times that
  # beside another test's processes on two cores.
  set_tests_properties(system.fleet_equals_sim.mixed.${profile}.${backend} PROPERTIES LABELS "system"
                       TIMEOUT 240 RUN_SERIAL TRUE)
endforeach()

# Cyclone DDS for every process, and a mixed deployment (the robot on Cyclone, the rest on Fast DDS).
wmr_run_equals_sim(run_equals_sim.cyclonedds.eight_matched.ideal 90 0 ${WMR_TASKS}/eight_matched.yaml
                   ideal --backend cyclonedds)
wmr_run_equals_sim(run_equals_sim.cyclonedds.parallel_parking_dfl.supermario 90 0
                   ${WMR_TASKS}/parallel_parking_dfl.yaml supermario --backend cyclonedds)
wmr_run_equals_sim(run_equals_sim.mixed.eight_offset.supermario 90 0 ${WMR_TASKS}/eight_offset.yaml
                   supermario --backend fastdds --backend-of robot=cyclonedds)
wmr_run_equals_sim(run_equals_sim.mixed.demo.ideal 90 0 ${WMR_TASKS}/demo.yaml ideal
                   --backend fastdds --backend-of robot=cyclonedds)

# Composed (wmr-compose, intra-process delivery): odometry, planner and controller in one process
# with the robot, the recorder and the supervisor outside; and all six in one process.
wmr_run_equals_sim(run_equals_sim.composed.eight_offset.supermario 90 0
                   ${WMR_TASKS}/eight_offset.yaml supermario --compose control=odometry,planner,controller)
wmr_run_equals_sim(run_equals_sim.composed.cyclonedds.parallel_parking_dfl.ideal 90 0
                   ${WMR_TASKS}/parallel_parking_dfl.yaml ideal --backend cyclonedds
                   --compose control=odometry,planner,controller)
wmr_run_equals_sim(run_equals_sim.composed_all.eight_matched.supermario 90 0
                   ${WMR_TASKS}/eight_matched.yaml supermario
                   --compose all=recorder,odometry,planner,controller,supervisor,robot)
wmr_run_equals_sim(run_equals_sim.composed_all.cyclonedds.demo.ideal 90 0 ${WMR_TASKS}/demo.yaml
                   ideal --backend cyclonedds
                   --compose all=recorder,odometry,planner,controller,supervisor,robot)

# Through the byte stream: the robot process drives wmr-board --lockstep over a pty with the serial
# driver (docs/DRIVERS.md). The 8-bit frames quantise as the supermario boards do, so the numbers
# are the in-process simulator's, bit for bit, on either vendor.
wmr_run_equals_sim(run_equals_sim.serial.parallel_parking_dfl.supermario 90 0
                   ${WMR_TASKS}/parallel_parking_dfl.yaml supermario --driver serial)
wmr_run_equals_sim(run_equals_sim.serial.eight_offset.supermario 90 0
                   ${WMR_TASKS}/eight_offset.yaml supermario --driver serial)
wmr_run_equals_sim(run_equals_sim.serial.cyclonedds.forward_parking_polar.supermario 90 0
                   ${WMR_TASKS}/forward_parking_polar.yaml supermario --driver serial
                   --backend cyclonedds)

# The real driver in real time through wmr-board (domains 224-227): the parking tasks reach the
# terminal bounds; 40 s of the eight tracks within 0.1 cm (mean) of the emulator driver; an
# unplugged board stops its wheels within 3 periods, the link is reported down and comes back;
# local_serial.yaml as shipped.
foreach(c IN ITEMS parking eight unplug deployment)
  if(c STREQUAL "parking")
    set(d 224)
  elseif(c STREQUAL "eight")
    set(d 225)
  elseif(c STREQUAL "unplug")
    set(d 226)
  else()
    set(d 227)
  endif()
  add_test(NAME system.serial_realtime.${c}
           COMMAND ${WMR_SYS}/serial_realtime.sh ${WMR_BIN} ${d} ${WMR_TASKS} ${c}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.serial_realtime.${c} PROPERTIES LABELS "system" TIMEOUT 240)
endforeach()
# The unplug with every process on Cyclone DDS (domain 228).
add_test(NAME system.serial_realtime.unplug.cyclonedds
         COMMAND ${WMR_SYS}/serial_realtime.sh ${WMR_BIN} 228 ${WMR_TASKS} unplug cyclonedds
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.serial_realtime.unplug.cyclonedds PROPERTIES LABELS "system"
                     TIMEOUT 240)

# The report is built from what was published: again from the recording, and refused when a
# control_state's reference is not what the planner sent (run_equals_sim.sh, WMR_TAMPER_PERIOD).
set_tests_properties(system.run_equals_sim.eight_matched.supermario PROPERTIES
                     ENVIRONMENT WMR_TAMPER_PERIOD=40)

# The radio losing 10 % of the frames both ways (supermario): the same numbers, but frames_lost
# counts the uplink's only (the downlink's are not on the bus).
wmr_run_equals_sim(run_equals_sim.radio_loss.eight_matched.supermario 90 0
                   ${WMR_TASKS}/eight_matched.yaml supermario --set radio.p_loss=0.1)
set_tests_properties(system.run_equals_sim.radio_loss.eight_matched.supermario PROPERTIES
                     ENVIRONMENT WMR_UPLINK_LOSSES_ONLY=1)

# Supervisor: a failing step with on_failure: continue (exit 1, the next step still runs), and a
# law that refuses to start (exit 1, the run stops there; its message is cut at string<128>).
wmr_run_equals_sim(run_equals_sim.continue_after_failure.ideal 60 1
                   ${WMR_SYS}/tasks/continue_after_failure.yaml ideal)
wmr_run_equals_sim(run_equals_sim.refused_start.ideal 60 1 ${WMR_SYS}/tasks/refused_start.yaml
                   ideal)
set_tests_properties(system.run_equals_sim.refused_start.ideal PROPERTIES
                     ENVIRONMENT WMR_TRUNCATED_ERRORS=1)

# Recordings: a lockstep recording has every sample (row counts = published, no seq gap); info,
# CSV export; replay on another domain re-recorded gives the same rows; bad input refused.
add_test(NAME system.recording.complete_export_replay
         COMMAND ${WMR_SYS}/recording.sh ${WMR_BIN} ${WMR_SYSTEM_DOMAIN}
                 ${WMR_TASKS}/parallel_parking_dfl.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.recording.complete_export_replay PROPERTIES LABELS "system;telemetry"
                     TIMEOUT 90)
math(EXPR WMR_SYSTEM_DOMAIN "${WMR_SYSTEM_DOMAIN} + 1")

# The recorder under faults (docs/RELIABILITY.md): SIGKILLed three times during a real-time run,
# it lost nothing older than one commit period (domain 230); recording onto a full disk (a tmpfs
# of 768 KiB in a mount namespace; root, else skipped) during a lockstep run, it names the file,
# the run still ends, wmr-run exits 4 and what was committed is readable.
add_test(NAME system.recorder.sigkill_bound
         COMMAND ${WMR_SYS}/recorder_faults.sh ${WMR_BIN} 230 kill
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME system.recorder.disk_full
         COMMAND ${WMR_SYS}/recorder_faults.sh ${WMR_BIN} 0 full
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.recorder.sigkill_bound system.recorder.disk_full PROPERTIES
                     LABELS "system;telemetry" TIMEOUT 90 SKIP_RETURN_CODE 77)

# Faults (docs/RELIABILITY.md, the kill table): SIGKILL of each component at a random moment of a
# real-time parking under restart: on-failure (it comes back; on the command path the watchdog
# stops the wheels within 3 periods; the goal is reached, or by rule the supervisor stops the
# run), of a lockstep eight (the launcher stops the rest, exit 3 within 5 s), and of the launcher
# itself. Every started process gone, nothing left in /dev/shm (each in a /dev/shm of its own:
# root, else skipped), the recording opens. wmr-run picks its own domain.
foreach(victim robot odometry planner controller supervisor recorder)
  add_test(NAME system.faults.realtime.${victim}
           COMMAND ${WMR_SYS}/faults.sh ${WMR_BIN} realtime ${victim}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME system.faults.lockstep.${victim}
           COMMAND ${WMR_SYS}/faults.sh ${WMR_BIN} lockstep ${victim}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.faults.realtime.${victim} system.faults.lockstep.${victim}
                       PROPERTIES LABELS "system;faults" TIMEOUT 120 SKIP_RETURN_CODE 77)
endforeach()
add_test(NAME system.faults.launcher COMMAND ${WMR_SYS}/faults.sh ${WMR_BIN} launcher
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.faults.launcher PROPERTIES LABELS "system;faults" TIMEOUT 120
                     SKIP_RETURN_CODE 77)

# MCAP export checked by npm's @mcap/core and @foxglove/omgidl-serialization: every record, the
# index, counts = wmr info, values = the SQLite rows (wmr-run picks its own domain). Skipped (77)
# only without node or tools/js/node_modules (tools/wmr setup).
add_test(NAME system.mcap.export_read_by_foxglove_libraries
         COMMAND ${WMR_SYS}/mcap.sh ${WMR_BIN} ${WMR_TASKS}/parallel_parking_dfl.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.mcap.export_read_by_foxglove_libraries PROPERTIES
                     LABELS "system;telemetry" TIMEOUT 120 SKIP_RETURN_CODE 77)

# wmr-bridge during a real-time run, read by Foxglove's own client library (npm's
# @foxglove/ws-protocol): the decoded poses equal the recording's; hostile requests are answered
# and refused by name (domains 207, 208). Skipped (77) only without node or tools/js/node_modules.
set(_bridge_domain 207)
foreach(_backend fastdds cyclonedds)
  add_test(NAME system.bridge.${_backend}
           COMMAND ${WMR_SYS}/bridge.sh ${WMR_BIN} ${_bridge_domain}
                   ${WMR_TASKS}/forward_parking_polar.yaml ${_backend}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.bridge.${_backend} PROPERTIES LABELS "system;telemetry" TIMEOUT 180
                       SKIP_RETURN_CODE 77)
  math(EXPR _bridge_domain "${_bridge_domain} + 1")
endforeach()

# The bridge and export benchmarks run and print their rows (tools/wmr bench bridge|export;
# the bridge bench on domain 209, 2 s, one robot: nothing dropped, ≥ 95 % delivered — a sample
# published while the discovery of the load's participant completes may be missed).
add_test(NAME system.bench.bridge_smoke
         COMMAND sh -c "'${PROJECT_SOURCE_DIR}/tools/bench/bridge.sh' '${WMR_BIN}' 1 2 fastdds 209 | tee /dev/stderr | awk 'NR == 2 && $1 == 1 && $2 == 11 && $3 == 280 && $4 >= 266 && $11 == 0 { ok = 1 } END { exit !ok }'")
set_tests_properties(system.bench.bridge_smoke PROPERTIES LABELS "bench" TIMEOUT 60)
add_test(NAME system.bench.export_smoke
         COMMAND sh -c "'${PROJECT_SOURCE_DIR}/tools/bench/export.sh' '${WMR_BIN}' '' 2 | tee /dev/stderr | grep -q 'samples/s'")
set_tests_properties(system.bench.export_smoke PROPERTIES LABELS "bench" TIMEOUT 60)

# The recorder benchmark runs (one robot, 20 Hz, 1 s) and loses nothing at the nominal load.
if(TARGET wmr-bench-recorder)
  add_test(NAME system.recording.bench_smoke
           COMMAND sh -c "'$<TARGET_FILE:wmr-bench-recorder>' --domain ${WMR_SYSTEM_DOMAIN} --robots 1 --rate 20 --seconds 1 --log-level warn | tee /dev/stderr | awk 'NR == 2 && $5 == 140 && $6 == 0 { ok = 1 } END { exit !ok }'")
  set_tests_properties(system.recording.bench_smoke PROPERTIES LABELS "system;telemetry" TIMEOUT 60)
  math(EXPR WMR_SYSTEM_DOMAIN "${WMR_SYSTEM_DOMAIN} + 1")
endif()

# Exit codes for a malformed task file (2, file:line, nothing started).
add_test(NAME system.exit_codes.malformed_task
         COMMAND ${WMR_SYS}/exit_codes.sh ${WMR_BIN} ${WMR_SYSTEM_DOMAIN} ${WMR_SYS}/tasks
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.exit_codes.malformed_task PROPERTIES LABELS "system" TIMEOUT 30)

# Numbers on command lines and in WMR_DOMAIN: refused with option, value and range (no DDS).
add_test(NAME system.cli_values
         COMMAND ${WMR_SYS}/cli_values.sh ${WMR_BIN} ${WMR_TASKS} ${PROJECT_SOURCE_DIR}/deploy/deployments
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.cli_values PROPERTIES LABELS "system" TIMEOUT 120)

# The launcher itself (no DDS).
add_test(NAME system.launch COMMAND ${WMR_SYS}/launch.sh ${WMR_BIN})
set_tests_properties(system.launch PROPERTIES LABELS "system" TIMEOUT 60)

# Real time: 20 Hz loops (about 11 s of wall time for the 9.6 s parking).
add_test(NAME system.realtime.forward_parking_polar
         COMMAND ${WMR_SYS}/realtime.sh ${WMR_BIN} 231 ${WMR_TASKS}/forward_parking_polar.yaml
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.realtime.forward_parking_polar PROPERTIES LABELS "system" TIMEOUT 60)

# wmr report --quick (tools/report): two paper experiments distributed, recorded, plotted, reported.
# wmr-run picks its own free domain (150..199) for each run.
add_test(NAME system.report_quick COMMAND ${WMR_SYS}/report_quick.sh ${WMR_BIN}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(system.report_quick PROPERTIES LABELS "system;report" TIMEOUT 300)

# Several machines on this one (docs/DEPLOYMENT.md): three hosts in network namespaces (root only).
# A lockstep run across them equals wmr sim byte for byte, on Fast DDS, on Cyclone, mixed, and with
# the Fast DDS discovery server (wmr-run picks a free domain: namespaces wmrn<domain>-*).
wmr_run_equals_sim(run_equals_sim.netns.eight_matched.supermario 120 0
                   ${WMR_TASKS}/eight_matched.yaml supermario --hosts netns)
wmr_run_equals_sim(run_equals_sim.netns.cyclonedds.parallel_parking_dfl.supermario 120 0
                   ${WMR_TASKS}/parallel_parking_dfl.yaml supermario --hosts netns
                   --backend cyclonedds)
wmr_run_equals_sim(run_equals_sim.netns.mixed.eight_offset.supermario 120 0
                   ${WMR_TASKS}/eight_offset.yaml supermario --hosts netns --backend fastdds
                   --backend-of robot=cyclonedds --backend-of controller=cyclonedds)
wmr_run_equals_sim(run_equals_sim.netns.discovery_server.forward_parking_polar.supermario 120 0
                   ${WMR_TASKS}/forward_parking_polar.yaml supermario --hosts netns
                   --discovery server)
foreach(t IN ITEMS eight_matched.supermario cyclonedds.parallel_parking_dfl.supermario
                   mixed.eight_offset.supermario discovery_server.forward_parking_polar.supermario)
  # Skipped (exit 77, with the reason) where network namespaces cannot be made.
  set_tests_properties(system.run_equals_sim.netns.${t} PROPERTIES SKIP_RETURN_CODE 77
                       LABELS "system;netns")
endforeach()
# Real time across the hosts, teardown on every exit path, the address allow-list, and what a
# broken network does (domains 212-217).
set(d 212)
foreach(c IN ITEMS realtime teardown allowlist linkdown dsrestart radio)
  add_test(NAME system.netns.${c}
           COMMAND ${WMR_SYS}/netns.sh ${WMR_BIN} ${d} ${c} ${WMR_TASKS}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.netns.${c} PROPERTIES LABELS "system;netns" TIMEOUT 180
                                                    SKIP_RETURN_CODE 77)
  math(EXPR d "${d} + 1")
endforeach()

# DDS Security (docs/SECURITY.md; domains 218-223): the identity files refused by name; secure
# lockstep runs equal wmr-sim on each vendor while an unauthenticated intruder listens and
# publishes NaN wheel commands (it receives nothing, the robot counts nothing); secure Fast DDS <->
# Cyclone fails upstream (refused by name; forced, the documented handshake error); the same
# intruder on a plain run does reach the robot (the control); an identity without the wheel_cmd
# permission cannot create the writer, refused by wmr and by each vendor itself.
find_package(nlohmann_json 3 REQUIRED)
add_executable(wmr-intruder tools/intruder.cpp)
target_link_libraries(wmr-intruder PRIVATE wmr_component nlohmann_json::nlohmann_json
                                           wmr_warnings)
foreach(c IN ITEMS files:218 lockstep_fastdds:219 lockstep_cyclonedds:220 mixed:221
                   control:222 permission:223)
  string(REPLACE ":" ";" parts ${c})
  list(GET parts 0 case)
  list(GET parts 1 dom)
  add_test(NAME system.security.${case}
           COMMAND ${WMR_SYS}/security.sh ${WMR_BIN} ${dom} ${case} ${WMR_TASKS}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.security.${case} PROPERTIES LABELS "system;security" TIMEOUT 180)
endforeach()

# wmr topic list/echo/hz against a real-time robot, odometry and controller (domains 203, 206, 210):
# each backend, and the tool on the other vendor than the processes.
foreach(c IN ITEMS "fastdds;203;fastdds" "cyclonedds;206;cyclonedds" "mixed;210;fastdds;cyclonedds")
  list(GET c 0 name)
  list(SUBLIST c 1 -1 args)
  add_test(NAME system.topic.${name} COMMAND ${WMR_SYS}/topic.sh ${WMR_BIN} ${args})
  set_tests_properties(system.topic.${name} PROPERTIES LABELS "system" TIMEOUT 180)
endforeach()
# wmr doctor: a crafted /dev/shm leftover reported and removed alone by --fix, a domain in use
# (205), a broken loopback profile (domains 204, 205).
add_test(NAME system.doctor COMMAND ${WMR_SYS}/doctor.sh ${WMR_BIN} 204 205)
set_tests_properties(system.doctor PROPERTIES LABELS "system" TIMEOUT 180)
