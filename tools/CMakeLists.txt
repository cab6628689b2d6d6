# Command-line tools. tools/wmr (bash) is the entry point; it runs the binaries built here.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Reporting shared by the tools: JSON, tables and CSV of runs.
add_library(wmr_report STATIC sim/report.cpp)
target_include_directories(wmr_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wmr_report PUBLIC wmr_core nlohmann_json::nlohmann_json PRIVATE wmr_warnings)

add_executable(wmr-sim sim/main.cpp)
target_link_libraries(wmr-sim PRIVATE wmr_report wmr_config CLI11::CLI11 yaml-cpp wmr_warnings)

# Launching deployments and distributed runs (wmr launch, wmr run).
add_subdirectory(launch)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run/CMakeLists.txt)
  add_subdirectory(run)
endif()
add_subdirectory(bench)

if(WMR_BUILD_TESTS)
  # The figure set of a run: 6 figures x (PNG, SVG), each PNG with real content.
  add_test(NAME plot_figures
           COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT
             '$<TARGET_FILE:wmr-sim>' parallel_parking --law dfl_posture --out $d >/dev/null
             /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/wmr_plot.py' $d/parallel_parking_dfl_posture.csv --out $d/fig >/dev/null
             test $(ls $d/fig | wc -l) -eq 12
             for f in $d/fig/*.png; do test $(stat -c %s $f) -gt 15000; done
             ! /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/wmr_plot.py' /etc/hostname --out $d/bad 2>/dev/null")
  set_tests_properties(plot_figures PROPERTIES LABELS "tools")
endif()
