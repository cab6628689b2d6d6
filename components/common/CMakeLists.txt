# wmr_component: what every process shares (options, participant, logging, signals) and the
# conversions core ↔ bus message. Includes wmr/bus only: no vendor DDS header.
add_library(wmr_component STATIC src/component.cpp src/convert.cpp src/estop.cpp)
add_library(wmr::component ALIAS wmr_component)
target_include_directories(wmr_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmr_component PUBLIC wmr_core wmr_config wmr::bus CLI11::CLI11 spdlog::spdlog
                                    PRIVATE wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_component_tests test/test_convert.cpp test/test_context.cpp
                                   test/test_options.cpp test/test_estop.cpp test/test_fleet.cpp)
  target_link_libraries(wmr_component_tests PRIVATE wmr_component GTest::gtest GTest::gtest_main
                                                    wmr_warnings)
  gtest_discover_tests(wmr_component_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
endif()
