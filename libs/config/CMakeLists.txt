# wmr_config: files → validated structs (task files today). Uses yaml-cpp; no DDS.
find_package(yaml-cpp REQUIRED)
add_library(wmr_config src/task_file.cpp src/fleet_file.cpp src/run_settings.cpp src/pose_text.cpp)
add_library(wmr::config ALIAS wmr_config)
target_include_directories(wmr_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmr_config PUBLIC wmr_core PRIVATE yaml-cpp wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_config_tests test/test_task_file.cpp test/test_fleet_file.cpp)
  target_link_libraries(wmr_config_tests PRIVATE wmr_config GTest::gtest GTest::gtest_main wmr_warnings)
  target_compile_definitions(wmr_config_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(wmr_config_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
endif()
