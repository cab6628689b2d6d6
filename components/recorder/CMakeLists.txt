# wmr-recorder: every topic of the robot(s) → one SQLite recording (docs/TELEMETRY.md).
find_package(nlohmann_json 3 REQUIRED)
add_library(wmr_recorder_app STATIC recorder_main.cpp)
target_include_directories(wmr_recorder_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_recorder_app PUBLIC wmr_component
                      PRIVATE wmr::telemetry nlohmann_json::nlohmann_json wmr_warnings)
target_compile_definitions(wmr_recorder_app PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(wmr-recorder main.cpp)
target_link_libraries(wmr-recorder PRIVATE wmr_recorder_app wmr_warnings)
