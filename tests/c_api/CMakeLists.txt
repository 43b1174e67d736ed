# C tests of the C interface (lib/rbslam/c): compiled as C99 with strict warnings, a small
# assert-based runner (runner.h, main.c) instead of doctest. One executable, one ctest test per
# group (the group name is the argument); runs on every target, Cortex-M through the emulator.
# The synthetic scenes are the C example's (examples/c_api/scenes.c).
add_executable(rbslam_c_api_tests main.c status_test.c pose_search_test.c grid_test.c mono_slam_test.c
  ${PROJECT_SOURCE_DIR}/examples/c_api/scenes.c)
target_include_directories(rbslam_c_api_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/c_api)
target_link_libraries(rbslam_c_api_tests PRIVATE rbslam::c)
set_target_properties(rbslam_c_api_tests PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(rbslam_c_api_tests PRIVATE -Wall -Wextra -Werror -pedantic)
if(NOT RBSLAM_BARE_METAL)
  target_link_libraries(rbslam_c_api_tests PRIVATE m)
endif()
rbslam_relaxed(rbslam_c_api_tests)
if(COMMAND rbslam_target_executable)  # bare metal: link the board support
  rbslam_target_executable(rbslam_c_api_tests)
endif()
foreach(_group status pose_search grid mono_slam)
  add_test(NAME c_api_${_group} COMMAND rbslam_c_api_tests ${_group})
endforeach()
