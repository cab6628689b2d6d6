# wmr-board: SuperMARIO's wheel boards + radio modem speaking docs/PROTOCOL.md on a tty (a pty pair
# or a device). Not a DDS process: it links the serial helpers and the core model only.
find_package(nlohmann_json 3 REQUIRED)
add_executable(wmr-board main.cpp board_app.cpp)
target_link_libraries(wmr-board PRIVATE wmr_serial CLI11::CLI11 nlohmann_json::nlohmann_json
                                        wmr_warnings)
