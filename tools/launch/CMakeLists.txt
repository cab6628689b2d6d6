# wmr-launch: runs a deployment file (deploy/deployments/), on this host or one host's part of a
# multi-host deployment; wmr-netns: network namespaces as hosts. No DDS.
add_library(wmr_launch STATIC deployment.cpp launcher.cpp dds_config.cpp netns.cpp domain_lock.cpp)
target_include_directories(wmr_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(nlohmann_json REQUIRED)
target_link_libraries(wmr_launch PRIVATE yaml-cpp nlohmann_json::nlohmann_json wmr_warnings)
# yaml_reader.hpp (header-only) from libs/config
target_include_directories(wmr_launch PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include
                                 ${PROJECT_SOURCE_DIR}/libs/core/include)

add_executable(wmr-launch main.cpp)
target_link_libraries(wmr-launch PRIVATE wmr_launch CLI11::CLI11 wmr_warnings)
target_include_directories(wmr-launch PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include
                                 ${PROJECT_SOURCE_DIR}/libs/core/include)

add_executable(wmr-netns netns_main.cpp)
target_link_libraries(wmr-netns PRIVATE wmr_launch CLI11::CLI11 wmr_warnings)
