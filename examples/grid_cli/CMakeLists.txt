# rbslam_grid: runs grid RBPF SLAM (OP / SMP / LP) on a CARMEN or BreezySLAM log and writes the
# map (PGM + YAML, PNG), the trajectory and an SVG; optional evaluation against the log's
# reference poses.
if(RBSLAM_BARE_METAL OR NOT TARGET rbslam::port_file)
  return()
endif()
add_library(rbslam_grid_runner STATIC log_runner.cc relative_error.cc)
target_include_directories(rbslam_grid_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rbslam_grid_runner PUBLIC rbslam::port_file)
rbslam_relaxed(rbslam_grid_runner)
# The CMake name rbslam_grid is taken by the core module library (lib/rbslam/grid), so the
# target is rbslam_grid_cli and the executable file is named rbslam_grid.
add_executable(rbslam_grid_cli main.cc)
set_target_properties(rbslam_grid_cli PROPERTIES OUTPUT_NAME rbslam_grid)
target_link_libraries(rbslam_grid_cli PRIVATE rbslam_grid_runner)
rbslam_relaxed(rbslam_grid_cli)

if(RBSLAM_BUILD_TESTS)
  # A failed write is an error (exit 3, the file named), never "wrote ..." with exit 0.
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/check_outputs)
  add_test(NAME grid_cli_outputs_written
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_grid_cli> -DWORK=${_work}
                   -DPREFIX=${_work}/out -DEXPECT_RC=0 "-DREGEX=wrote .*out_map.pgm"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.cmake)
  add_test(NAME grid_cli_outputs_unwritable
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:rbslam_grid_cli> -DWORK=${_work}_bad
                   -DPREFIX=/nonexistent_rbslam_dir/x -DEXPECT_RC=3
                   "-DREGEX=cannot write /nonexistent_rbslam_dir/x.*output file\\(s\\) not written"
                   "-DNOT_REGEX=wrote /nonexistent"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_outputs.cmake)
  set_tests_properties(grid_cli_outputs_written grid_cli_outputs_unwritable PROPERTIES TIMEOUT 60)
endif()
