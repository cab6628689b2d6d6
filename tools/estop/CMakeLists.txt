# The emergency stop (tools/wmr estop, docs/SECURITY.md).
add_executable(wmr-estop estop_main.cpp)
target_link_libraries(wmr-estop PRIVATE wmr_component wmr_warnings)
