# wmr-lockstep-check: a minimal supervisor that checks a lockstep run against sim::run.
add_executable(wmr-lockstep-check main.cpp)
target_link_libraries(wmr-lockstep-check PRIVATE wmr_component wmr_warnings)

if(WMR_BUILD_TESTS)
  # Multi-process smoke checks (domains 120-129 are this folder's).
  set(_smoke ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_smoke.sh)
  set(_bin $<TARGET_FILE_DIR:wmr-lockstep-check>)
  add_test(NAME components.lockstep.forward_parking_polar
           COMMAND bash ${_smoke} ${_bin} 120 forward_parking polar)
  add_test(NAME components.lockstep.eight_dfl_supermario
           COMMAND bash ${_smoke} ${_bin} 121 eight_matched dfl -- --profile supermario)
  add_test(NAME components.lockstep.parallel_parking_two_robots
           COMMAND bash ${_smoke} ${_bin} 122 parallel_parking dfl_posture mario luigi)
  add_test(NAME components.lockstep.forward_parking_cyclonedds
           COMMAND bash ${_smoke} ${_bin} 123 forward_parking smooth_tv -- --backend cyclonedds)
  add_test(NAME components.lockstep.forward_parking_lossy_radio
           COMMAND bash ${_smoke} ${_bin} 124 forward_parking polar
                   -- --profile supermario --set radio.p_loss=0.1)
  # The checker itself: a period that never arrived (dropped on purpose) fails the check.
  add_test(NAME components.lockstep.checker_requires_every_period
           COMMAND bash -c "out=$(WMR_LOCKSTEP_CHECK_DROP_PERIOD=17 bash '${_smoke}' '${_bin}' 125 forward_parking polar); rc=$?; echo \"$out\"; [[ $rc -eq 1 ]] && grep -q '\"missing\": 1,' <<<\"$out\"")
  set_tests_properties(components.lockstep.checker_requires_every_period PROPERTIES
                       LABELS "components" TIMEOUT 180)
  set_tests_properties(components.lockstep.forward_parking_lossy_radio
                       components.lockstep.forward_parking_polar
                       components.lockstep.eight_dfl_supermario
                       components.lockstep.parallel_parking_two_robots
                       components.lockstep.forward_parking_cyclonedds
                       PROPERTIES LABELS "components" TIMEOUT 180)
endif()
