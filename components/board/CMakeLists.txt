# wmr-board: SuperMARIO's wheel boards + radio modem speaking docs/PROTOCOL.md on a tty (a pty pair
# or a device). Not a DDS process: it links the serial helpers and the core model only.
find_package(nlohmann_json 3 REQUIRED)
add_executable(wmr-board main.cpp board_app.cpp)
target_link_libraries(wmr-board PRIVATE wmr_serial wmr_config CLI11::CLI11
                                        nlohmann_json::nlohmann_json wmr_warnings)

if(WMR_BUILD_TESTS)
  # wmr-board as a process over its pty: pacing, rate, watchdog, unplug, faults, and lockstep
  # against robot::EmulatorDriver in-process.
  add_executable(wmr_board_tests test/board_test.cpp)
  target_link_libraries(wmr_board_tests PRIVATE wmr_serial nlohmann_json::nlohmann_json
                                                GTest::gtest GTest::gtest_main wmr_warnings)
  target_compile_definitions(wmr_board_tests PRIVATE WMR_BOARD_BIN="$<TARGET_FILE:wmr-board>")
  add_dependencies(wmr_board_tests wmr-board)
  gtest_discover_tests(wmr_board_tests TEST_PREFIX "components.board." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "components" TIMEOUT 60)
endif()
