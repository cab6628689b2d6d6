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
add_subdirectory(security)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/run/CMakeLists.txt)
  add_subdirectory(run)
endif()
add_subdirectory(recording)
add_subdirectory(estop)
add_subdirectory(topic)

# A recording read back with libs/telemetry's typed reader (checks the plotter's test fixture).
if(TARGET wmr_telemetry)
  add_executable(wmr-recording-check plot/recording_check.cpp)
  target_link_libraries(wmr-recording-check PRIVATE wmr_telemetry wmr_warnings)
endif()
add_subdirectory(bench)

if(WMR_BUILD_TESTS)
  add_subdirectory(test)  # input checks of the tools (no DDS)
  # The figure set of a run: 6 figures x (PNG, SVG), each PNG with real content.
  add_test(NAME plot_figures
           COMMAND bash -c "set -e; d=$(mktemp -d); trap 'rm -rf $d' EXIT
             '$<TARGET_FILE:wmr-sim>' parallel_parking --law dfl_posture --out $d >/dev/null
             /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/wmr_plot.py' $d/parallel_parking_dfl_posture.csv --out $d/fig >/dev/null
             test $(ls $d/fig | wc -l) -eq 12
             for f in $d/fig/*.png; do test $(stat -c %s $f) -gt 15000; done
             ! /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/wmr_plot.py' /etc/hostname --out $d/bad 2>/dev/null")
  set_tests_properties(plot_figures PROPERTIES LABELS "tools;plot")
  # wmr plot on a recording: a schema-exact fixture recording (docs/TELEMETRY.md) built from wmr-sim
  # traces reads back as its trace, gives every figure with content; bad inputs are refused by name.
  add_test(NAME plot_recording
           COMMAND ${CMAKE_COMMAND} -E env WMR_SIM=$<TARGET_FILE:wmr-sim>
                   /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot/test_wmr_plot.py)
  set_tests_properties(plot_recording PROPERTIES LABELS "tools;plot" TIMEOUT 300)
  if(TARGET wmr-recording-check)
    # The fixture is a recording for the C++ reader too: every topic decodes as its message type,
    # with exactly the rows the fixture promises (pipefail: the checker's exit code is not lost
    # behind tee; the whole topic list is compared, not a sample of it).
    add_test(NAME plot_fixture_is_a_recording
             COMMAND bash -c "set -eo pipefail; d=$(mktemp -d); trap 'rm -rf $d' EXIT
               '$<TARGET_FILE:wmr-sim>' eight_offset --law dfl --out $d >/dev/null
               /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/make_fixture_recording.py' $d/eight_offset_dfl.csv --law dfl --out $d/r.db >/dev/null
               '$<TARGET_FILE:wmr-recording-check>' $d/r.db | tee $d/out
               grep '^mario/' $d/out | sort > $d/topics
               printf '%s\\n' 'mario/clock 2513' 'mario/control_state 2513' 'mario/emergency_stop 0' 'mario/encoders 0' 'mario/ground_truth 2513' 'mario/pose 2513' 'mario/reference 2513' 'mario/robot_status 126' 'mario/task 2' 'mario/task_status 4' 'mario/wheel_cmd 0' | sort | diff - $d/topics
               /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/plot/make_fixture_recording.py' $d/eight_offset_dfl.csv --law dfl --out $d/bad.db --no-format >/dev/null
               ! '$<TARGET_FILE:wmr-recording-check>' $d/bad.db 2>/dev/null")
    set_tests_properties(plot_fixture_is_a_recording PROPERTIES LABELS "tools;plot" TIMEOUT 60)
  endif()
  # wmr report's matrix is wmr sim all's, and deploy/tasks/paper/*.yaml run those experiments
  # exactly (every JSON number of wmr-sim --task = wmr-sim SCENARIO --law LAW, both profiles).
  add_test(NAME report_paper_tasks
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/check_paper_tasks.py
                   $<TARGET_FILE:wmr-sim>)
  set_tests_properties(report_paper_tasks PROPERTIES LABELS "tools;report" TIMEOUT 120)
  # wmr report's transient of ||e_p|| (first minimum, overshoot, 1 cm settle; the claim "smaller
  # overshoot with DFL") on synthetic error series and a synthetic run.
  add_test(NAME report_transient
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report/test_transient.py)
  set_tests_properties(report_transient PROPERTIES LABELS "tools;report" TIMEOUT 60)
  # wmr report refuses bad options before it starts anything (exit 2, the bad value named).
  set(r "/usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/report/wmr_report.py' --out $d/r --wmr-run '$<TARGET_FILE:wmr-sim>'")
  add_test(NAME report_bad_input
           COMMAND bash -c "d=$(mktemp -d); trap 'rm -rf $d' EXIT; set -e
             ${r} --only warp 2>$d/e1 && exit 1; grep -qF -- '--only warp: expected SCENARIO[:LAW] of the matrix: eight_matched:linear' $d/e1
             ${r} --only forward_parking:warp 2>$d/e2 && exit 1; grep -q -- '--only forward_parking:warp' $d/e2
             ${r} --profile mars 2>$d/e3 && exit 1; grep -q -- '--profile mars: expected ideal or supermario' $d/e3
             /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/report/wmr_report.py' --out $d/r --wmr-run $d/none 2>$d/e4 && exit 1; grep -qF -- '/none: no such executable' $d/e4
             test ! -e $d/r/report.md")
  set_tests_properties(report_bad_input PROPERTIES LABELS "tools;report" TIMEOUT 60)
endif()
