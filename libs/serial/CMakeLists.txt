# wmr_serial: POSIX serial lines (termios, pseudo-terminals) and the serial wheel driver
# (docs/DRIVERS.md). Knows no DDS; the robot process and wmr-board use it.
file(GLOB WMR_SERIAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wmr_serial ${WMR_SERIAL_SOURCES})
target_include_directories(wmr_serial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmr_serial PUBLIC wmr_core PRIVATE util wmr_warnings)

if(WMR_BUILD_TESTS)
  file(GLOB WMR_SERIAL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test/*.cpp)
  if(WMR_SERIAL_TESTS)
    add_executable(wmr_serial_tests ${WMR_SERIAL_TESTS})
    target_link_libraries(wmr_serial_tests PRIVATE wmr_serial GTest::gtest GTest::gtest_main
                                                   wmr_warnings)
    gtest_discover_tests(wmr_serial_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS "unit" TIMEOUT 60)
  endif()
endif()
