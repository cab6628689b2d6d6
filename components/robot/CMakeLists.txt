find_package(nlohmann_json 3 REQUIRED)
add_library(wmr_robot_app STATIC robot_app.cpp robot_main.cpp)
target_include_directories(wmr_robot_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_robot_app PUBLIC wmr_component
                                    PRIVATE wmr_serial nlohmann_json::nlohmann_json wmr_warnings)

add_executable(wmr-robot main.cpp)
target_link_libraries(wmr-robot PRIVATE wmr_robot_app wmr_warnings)

if(WMR_BUILD_TESTS)
  # A misbehaving controller against the real robot process (test/robot_refusals.sh). Domains
  # 130-139 are this folder's (components/lockstep_check has 120-129).
  add_executable(wmr-robot-probe test/robot_probe.cpp)
  target_link_libraries(wmr-robot-probe PRIVATE wmr_component nlohmann_json::nlohmann_json
                                                wmr_warnings)
  add_test(NAME components.robot.refusals
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/robot_refusals.sh
                   $<TARGET_FILE_DIR:wmr-robot> 130)
  set_tests_properties(components.robot.refusals PROPERTIES LABELS "components" TIMEOUT 60)
endif()
if(WMR_BUILD_TESTS)
  # A robot process replaced mid-deployment (real time, two robots on one controller).
  add_test(NAME components.robot.swap
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/robot_swap.sh
                   $<TARGET_FILE_DIR:wmr-robot> 131
                   ${PROJECT_SOURCE_DIR}/deploy/tasks/forward_parking_polar.yaml)
  set_tests_properties(components.robot.swap PROPERTIES LABELS "components" TIMEOUT 90)
endif()
if(WMR_BUILD_TESTS)
  # The emergency stop in real time: obeyed within a period, latched for a late robot, released.
  add_test(NAME components.robot.estop
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/robot_estop.sh
                   $<TARGET_FILE_DIR:wmr-robot> 132
                   ${PROJECT_SOURCE_DIR}/deploy/tasks/forward_parking_polar.yaml)
  set_tests_properties(components.robot.estop PROPERTIES LABELS "components" TIMEOUT 120)
endif()
