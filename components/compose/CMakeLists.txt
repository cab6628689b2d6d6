# wmr-compose: several components in one process (docs/DEPLOYMENT.md, "Several components in one
# process").
add_executable(wmr-compose main.cpp)
target_link_libraries(wmr-compose PRIVATE wmr_robot_app wmr_odometry_app wmr_planner_app
                                          wmr_controller_app wmr_supervisor wmr_recorder_app
                                          wmr_warnings)
