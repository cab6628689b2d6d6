# wmr-bench-realtime (tools/wmr bench realtime): the real-time deployment's latency, jitter, CPU
# and memory (docs/PERFORMANCE.md).
add_executable(wmr-bench-realtime realtime.cpp)
target_link_libraries(wmr-bench-realtime PRIVATE wmr_launch wmr_config wmr_core CLI11::CLI11
                                                 nlohmann_json::nlohmann_json wmr_warnings)

if(WMR_BUILD_TESTS)
  # Smoke: 100 cycles at 50 Hz on domain 132 (components/robot has 130-139); every field there,
  # p99 finite. The measurement itself is the bench command, not a timed test.
  add_test(NAME tools.bench_realtime_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_realtime_smoke.sh
                   $<TARGET_FILE:wmr-bench-realtime> 132)
  set_tests_properties(tools.bench_realtime_smoke PROPERTIES LABELS "tools;bench" TIMEOUT 60)
  # Smoke of tools/wmr bench fleet (tools/bench/fleet.py): 4 robots for 2 s in real time, split and
  # composed, on domain 135.
  add_test(NAME tools.bench_fleet_smoke
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_fleet_smoke.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} 135)
  set_tests_properties(tools.bench_fleet_smoke PROPERTIES LABELS "tools;bench" TIMEOUT 120)
endif()

# wmr-bench-serial (tools/wmr bench serial): the serial driver against wmr-board through a pty,
# latencies beside the radio model's prediction, link utilisation, CPU and RSS.
add_executable(wmr-bench-serial serial.cpp)
target_link_libraries(wmr-bench-serial PRIVATE wmr_launch wmr_serial CLI11::CLI11
                                               nlohmann_json::nlohmann_json wmr_warnings)
target_include_directories(wmr-bench-serial PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include
                                 ${PROJECT_SOURCE_DIR}/libs/core/include)
add_dependencies(wmr-bench-serial wmr-board)
if(WMR_BUILD_TESTS)
  # Smoke: 40 periods. Not a timing target (the bench command measures; docs/PERFORMANCE.md has
  # the figures): every period measured, no CRC error, and the medians within 25 % of the
  # byte-timing model — wide enough for a loaded 2-core machine (10 % failed there at +10.8 %),
  # narrow enough to catch a wrong baud or pacing.
  add_test(NAME tools.bench_serial_smoke
           COMMAND bash -c "set -eo pipefail; '$<TARGET_FILE:wmr-bench-serial>' --periods 40 --json | /usr/bin/python3 -c \"import json,sys; j=json.load(sys.stdin); ks=('report_to_server','command_to_applied'); ok=all(abs(j[k]['median_diff_percent'])<25 and j[k]['measured']['count']==j['periods'] for k in ks) and j['link']['driver_crc_errors']==0; print(json.dumps(j)); sys.exit(0 if ok else 1)\"")
  set_tests_properties(tools.bench_serial_smoke PROPERTIES LABELS "tools;bench" TIMEOUT 60)
endif()

# wmr-bench-radio (tools/wmr bench radio, root): can DDS itself cross a 4800 bit/s link? A writer
# and a reader of wheel commands on two network namespaces with a capped link (radio.sh).
add_executable(wmr-bench-radio radio.cpp)
target_link_libraries(wmr-bench-radio PRIVATE wmr_component nlohmann_json::nlohmann_json CLI11::CLI11
                                              wmr_warnings)
