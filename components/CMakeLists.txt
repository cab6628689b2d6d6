# components/: one DDS process per folder (docs/COMPONENTS.md). Each folder is added when it
# exists, so that folders can land independently.
find_package(CLI11 CONFIG REQUIRED)
find_package(spdlog REQUIRED)

set(WMR_COMPONENT_DIRS common robot odometry planner controller supervisor recorder compose
    lockstep_check board bridge)
foreach(dir IN LISTS WMR_COMPONENT_DIRS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
