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
endif()
