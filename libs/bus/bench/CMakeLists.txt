# wmr-bench-latency (tools/wmr bench latency): ping-pong between two processes through the bus,
# and the raw vendor baselines. Built always (it is a tool, not a Google Benchmark).
find_package(CLI11 CONFIG REQUIRED)

# The raw baselines include generated headers of one vendor each: separate libraries, so that
# the two generated `wheel_command.h` never meet on one include path.
add_library(wmr_bench_raw_fastdds STATIC raw_fastdds.cpp)
target_link_libraries(wmr_bench_raw_fastdds PRIVATE wmr_bus_fastdds wmr_warnings)
add_library(wmr_bench_raw_cyclonedds STATIC raw_cyclonedds.cpp)
target_link_libraries(wmr_bench_raw_cyclonedds PRIVATE wmr_bus_cyclonedds wmr_warnings)

add_executable(wmr-bench-latency latency_main.cpp bus_endpoint.cpp)
target_link_libraries(wmr-bench-latency PRIVATE wmr::bus wmr_bench_raw_fastdds
                                                wmr_bench_raw_cyclonedds CLI11::CLI11 wmr_warnings)
# cli_checks.hpp (header-only) from libs/config: the options' values checked with their range
target_include_directories(wmr-bench-latency PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include
                                 ${PROJECT_SOURCE_DIR}/libs/core/include)
