add_library(wmr_odometry_app STATIC odometry_app.cpp odometry_main.cpp)
target_include_directories(wmr_odometry_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_odometry_app PUBLIC wmr_component PRIVATE wmr_warnings)

add_executable(wmr-odometry main.cpp)
target_link_libraries(wmr-odometry PRIVATE wmr_odometry_app wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_odometry_tests test_odometry_state.cpp)
  target_link_libraries(wmr_odometry_tests PRIVATE wmr_odometry_app GTest::gtest GTest::gtest_main
                                                   wmr_warnings)
  gtest_discover_tests(wmr_odometry_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
endif()
