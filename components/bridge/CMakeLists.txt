# wmr-bridge: the live bus for Foxglove over its WebSocket protocol (docs/TELEMETRY.md).
# Boost.Beast (header-only, Debian's libboost-dev): maintained with Boost, does the HTTP upgrade
# and subprotocol negotiation itself; Debian's websocketpp is unmaintained since 2020.
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(wmr-bridge main.cpp foxglove_server.cpp)
target_link_libraries(wmr-bridge PRIVATE wmr_component Boost::headers nlohmann_json::nlohmann_json
                                         wmr_warnings)
