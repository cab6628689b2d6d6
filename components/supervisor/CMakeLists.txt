# wmr-supervisor: runs a task file over the bus (task → controller, planner; task_status back).
add_library(wmr_supervisor STATIC supervisor.cpp supervisor_main.cpp)
target_include_directories(wmr_supervisor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_supervisor PUBLIC wmr_component PRIVATE wmr_warnings)

add_executable(wmr-supervisor main.cpp)
target_link_libraries(wmr-supervisor PRIVATE wmr_supervisor wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_supervisor_tests test_supervisor.cpp)
  target_link_libraries(wmr_supervisor_tests PRIVATE wmr_supervisor wmr_config GTest::gtest
                                                     GTest::gtest_main wmr_warnings)
  target_compile_definitions(wmr_supervisor_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(wmr_supervisor_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
endif()
