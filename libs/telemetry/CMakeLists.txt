# wmr_telemetry: recordings (docs/TELEMETRY.md) — SQLite in WAL mode, one table per topic, written
# and read with the bus field tables. Uses the bus's plain message structs; no DDS.
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json REQUIRED)
add_library(wmr_telemetry STATIC src/sqlite.cpp src/writer.cpp src/reader.cpp src/mcap.cpp
                                 src/export_mcap.cpp)
add_library(wmr::telemetry ALIAS wmr_telemetry)
target_include_directories(wmr_telemetry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmr_telemetry PUBLIC wmr_bus_common nlohmann_json::nlohmann_json
                                    PRIVATE SQLite::SQLite3 wmr_warnings)

if(WMR_BUILD_TESTS)
  add_executable(wmr_telemetry_tests test/test_codec.cpp test/test_recording.cpp test/test_mcap.cpp)
  target_link_libraries(wmr_telemetry_tests PRIVATE wmr_telemetry SQLite::SQLite3 GTest::gtest
                                                    GTest::gtest_main wmr_warnings)
  gtest_discover_tests(wmr_telemetry_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS "unit" TIMEOUT 120)
endif()

if(WMR_BUILD_BENCHMARKS)
  add_executable(wmr_telemetry_bench bench/bench_writer.cpp)
  target_link_libraries(wmr_telemetry_bench PRIVATE wmr_telemetry benchmark::benchmark
                                                    wmr_warnings)
endif()
