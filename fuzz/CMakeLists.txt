# Fuzz targets (docs/CONTRIBUTING.md, "Fuzzing"): one per parser of hostile input, each with its
# seed corpus in corpus/<target>/ (and every finding kept there as a regression input).
#   WMR_BUILD_FUZZERS=ON (the `fuzz` preset: clang, build/fuzz): libFuzzer executables
#     bin/fuzz_<target>, run by `tools/wmr fuzz [TARGET] [--seconds N]`.
#   otherwise (the normal gcc build): the same targets with replay_main.cpp, a ctest per target
#     (fuzz.<target>.corpus, label unit) that runs the corpus.
set(WMR_FUZZ_TARGETS task_file deployment qos_yaml run_settings frame_decoder recording)
set(_libs_task_file wmr_config)
set(_libs_deployment wmr_launch)
set(_libs_qos_yaml wmr_bus_common)
set(_libs_run_settings wmr_config)
set(_libs_frame_decoder wmr_core)
set(_libs_recording wmr_telemetry)
foreach(t IN LISTS WMR_FUZZ_TARGETS)
  if(WMR_BUILD_FUZZERS)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} fuzz_${t}.cpp replay_main.cpp)
    if(WMR_BUILD_TESTS)
      add_test(NAME fuzz.${t}.corpus COMMAND fuzz_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
      set_tests_properties(fuzz.${t}.corpus PROPERTIES LABELS "unit;fuzz" TIMEOUT 60)
    endif()
  endif()
  target_link_libraries(fuzz_${t} PRIVATE ${_libs_${t}} wmr_warnings)
endforeach()
target_include_directories(fuzz_deployment PRIVATE ${PROJECT_SOURCE_DIR}/tools)
