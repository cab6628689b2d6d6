# wmr-recorder: every topic of the robot(s) → one SQLite recording (docs/TELEMETRY.md).
find_package(nlohmann_json 3 REQUIRED)
add_executable(wmr-recorder main.cpp)
target_link_libraries(wmr-recorder PRIVATE wmr_component wmr::telemetry nlohmann_json::nlohmann_json
                                           wmr_warnings)
target_compile_definitions(wmr-recorder PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
