# wmr-topic: list, echo, hz of the live bus (tools/wmr topic; docs/RUNNING.md).
add_library(wmr_topic STATIC topic.cpp)
target_include_directories(wmr_topic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_topic PUBLIC wmr_bus_common PRIVATE wmr_warnings)

add_executable(wmr-topic topic_main.cpp)
target_link_libraries(wmr-topic PRIVATE wmr_topic wmr_component wmr::telemetry wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_topic_tests test_topic.cpp)
  target_link_libraries(wmr_topic_tests PRIVATE wmr_topic GTest::gtest GTest::gtest_main
                                                wmr_warnings)
  gtest_discover_tests(wmr_topic_tests TEST_PREFIX "tools.topic." DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "unit" TIMEOUT 60)
endif()
