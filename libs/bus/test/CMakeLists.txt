# Tests of libs/bus (label "bus"). Each test has its own DDS domain (test_domains.hpp), so
# `ctest -j2` is safe; test_main.cpp checks that nothing is left in /dev/shm.
# gtest_discover_tests keeps only the first label of a list and drops the properties after it
# (LABELS "bus;unit" TIMEOUT 60 became LABELS=bus, no timeout): "bus" comes from the directory,
# each call gives at most one more label.
set_property(DIRECTORY PROPERTY LABELS bus)
add_library(wmr_bus_test_support STATIC test_support.cpp shm_cleanup.cpp test_main.cpp)
target_include_directories(wmr_bus_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_bus_test_support PUBLIC wmr::bus GTest::gtest PRIVATE wmr_warnings)

# The suite, registered once per backend.
add_executable(wmr_bus_suite test_suite.cpp)
target_link_libraries(wmr_bus_suite PRIVATE wmr_bus_test_support wmr_warnings)
foreach(_backend fastdds cyclonedds)
  gtest_discover_tests(wmr_bus_suite TEST_PREFIX "bus.${_backend}."
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "WMR_BACKEND=${_backend}" TIMEOUT 120)
endforeach()

# Fast DDS backend specifics (includes its internal header and the generated types).
add_executable(wmr_bus_fastdds_tests test_fastdds.cpp)
target_link_libraries(wmr_bus_fastdds_tests PRIVATE wmr_bus_test_support wmr_bus_fastdds
                                                    wmr_warnings)
gtest_discover_tests(wmr_bus_fastdds_tests TEST_PREFIX "bus.fastdds_backend."
  TEST_FILTER "-FastddsShm.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
# FastddsShm makes zombie segments in /dev/shm on purpose (a killed child): every other test that
# runs meanwhile would see zombies "new since it started" and count them as its own. It runs
# alone (RUN_SERIAL), so that no parallel test races it.
gtest_discover_tests(wmr_bus_fastdds_tests TEST_PREFIX "bus.fastdds_backend."
  TEST_FILTER "FastddsShm.*" DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 RUN_SERIAL TRUE)

# Cyclone DDS backend specifics.
add_executable(wmr_bus_cyclonedds_tests test_cyclonedds.cpp)
target_link_libraries(wmr_bus_cyclonedds_tests PRIVATE wmr_bus_test_support wmr_bus_cyclonedds
                                                       wmr_warnings)
gtest_discover_tests(wmr_bus_cyclonedds_tests TEST_PREFIX "bus.cyclonedds_backend."
  DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Pure tests: messages, topic names, profile files, backend choice (no DDS traffic).
add_executable(wmr_bus_unit_tests test_unit.cpp)
target_link_libraries(wmr_bus_unit_tests PRIVATE wmr_bus_test_support wmr_warnings)
gtest_discover_tests(wmr_bus_unit_tests TEST_PREFIX "bus.unit."
  DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit TIMEOUT 60)

# msggen (the IDL → C++ generator): crafted IDL files are refused with file:line; a good one
# generates the same text twice.
add_test(NAME bus.unit.msggen_refuses_bad_idl
  COMMAND bash ${PROJECT_SOURCE_DIR}/libs/bus/msggen/test/msggen_errors.sh ${WMR_PYTHON3}
          ${PROJECT_SOURCE_DIR}/libs/bus/msggen/msggen.py)
set_tests_properties(bus.unit.msggen_refuses_bad_idl PROPERTIES LABELS "bus;unit" TIMEOUT 60)

# Fast DDS ↔ Cyclone DDS, every topic type, both ways.
add_executable(wmr_bus_interop_tests test_interop.cpp)
target_link_libraries(wmr_bus_interop_tests PRIVATE wmr_bus_test_support wmr_warnings)
gtest_discover_tests(wmr_bus_interop_tests TEST_PREFIX "bus.interop."
  DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180)

# Multi-process: the latency benchmark spawns its pong side (and stops it by PID); a short run
# of the bus cases, domains 100..109 (test_domains.hpp: kBenchSmoke).
# Its exit code counts (PASS_REGULAR_EXPRESSION made ctest ignore it), and each of the four cases
# must have its table row with 300 round trips.
add_test(NAME bus.bench_latency_smoke
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_latency_smoke.sh $<TARGET_FILE:wmr-bench-latency> 100)
set_tests_properties(bus.bench_latency_smoke PROPERTIES TIMEOUT 180)
