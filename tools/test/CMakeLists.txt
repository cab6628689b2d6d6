# Input checks of the tools, no DDS (labels tools, unit): deployment files, command-line values.
# gtest_discover_tests keeps only the first of a list of labels (and drops what follows it, e.g.
# TIMEOUT), so the second label comes from the directory.
set_property(DIRECTORY PROPERTY LABELS tools)
add_executable(wmr_tools_tests test_deployment.cpp test_domain_lock.cpp test_report.cpp
                               test_cli_checks.cpp test_security.cpp)
target_link_libraries(wmr_tools_tests PRIVATE wmr_launch wmr_security_tools wmr_report CLI11::CLI11 GTest::gtest GTest::gtest_main
                                              wmr_warnings)
target_include_directories(wmr_tools_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/config/include
                                 ${PROJECT_SOURCE_DIR}/libs/core/include)
target_compile_definitions(wmr_tools_tests PRIVATE WMR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(wmr_tools_tests TEST_PREFIX "tools." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS unit TIMEOUT 60)
