# wmr-launch: runs a deployment file on the local host (deploy/deployments/). No DDS.
add_library(wmr_launch STATIC deployment.cpp launcher.cpp domain_lock.cpp)
target_include_directories(wmr_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wmr_launch PRIVATE yaml-cpp wmr_warnings)
# yaml_reader.hpp (header-only) from libs/config
target_include_directories(wmr_launch PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include)

add_executable(wmr-launch main.cpp)
target_link_libraries(wmr-launch PRIVATE wmr_launch CLI11::CLI11 wmr_warnings)
target_include_directories(wmr-launch PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include)
