add_library(wmr_controller_app STATIC controller_app.cpp controller_main.cpp)
target_include_directories(wmr_controller_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_controller_app PUBLIC wmr_component PRIVATE wmr_warnings)

add_executable(wmr-controller main.cpp)
target_link_libraries(wmr-controller PRIVATE wmr_controller_app wmr_warnings)
