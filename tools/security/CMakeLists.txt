# wmr-security: DDS Security folders (CA, identities, governance, permissions) made with Debian's
# openssl from the topic table and a deployment file (docs/SECURITY.md). No DDS.
add_library(wmr_security_tools STATIC security_init.cpp)
target_include_directories(wmr_security_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(wmr_security_tools PUBLIC wmr_launch wmr_bus_common PRIVATE wmr_warnings)

add_executable(wmr-security main.cpp)
target_link_libraries(wmr-security PRIVATE wmr_security_tools CLI11::CLI11 wmr_warnings)
