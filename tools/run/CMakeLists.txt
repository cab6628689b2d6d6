# wmr-run: a task file on the distributed system (through wmr_launch), reported from the recording
# with the same report code as wmr-sim.
add_executable(wmr-run main.cpp recording.cpp)
target_include_directories(wmr-run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${PROJECT_SOURCE_DIR}/components)
target_link_libraries(wmr-run PRIVATE wmr_launch wmr_report wmr_config wmr_core wmr_component wmr::telemetry
                                      CLI11::CLI11 wmr_warnings)
