# Recordings (docs/TELEMETRY.md): wmr-recording (info, export to CSV) and wmr-replay (back onto
# the bus with the original timing).
add_executable(wmr-recording recording_main.cpp)
target_link_libraries(wmr-recording PRIVATE wmr::telemetry CLI11::CLI11 wmr_warnings)

add_executable(wmr-replay replay_main.cpp)
target_link_libraries(wmr-replay PRIVATE wmr_component wmr::telemetry wmr_warnings)

# The recorder's throughput, CPU and memory (tools/wmr bench recorder).
add_executable(wmr-bench-recorder bench_recorder.cpp)
target_link_libraries(wmr-bench-recorder PRIVATE wmr_component wmr_launch wmr::telemetry
                                                 wmr_warnings)
