add_library(wmr_planner_app STATIC planner_app.cpp planner_main.cpp)
target_include_directories(wmr_planner_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_planner_app PUBLIC wmr_component PRIVATE wmr_warnings)

add_executable(wmr-planner main.cpp)
target_link_libraries(wmr-planner PRIVATE wmr_planner_app wmr_warnings)
