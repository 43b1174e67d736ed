# C example of the C interface (lib/rbslam/c): a pose search and a few grid filter steps,
# compiled as C99 with -Wall -Wextra -Werror. On the host a plain program; on Cortex-M a firmware
# image linked NO_HEAP (every heap entry point is a link error), output through semihosting.
# Tests (ctest):
#   c_api_example          runs it (exit code = failed checks)
#   c_api_example_no_heap  bare metal: no heap symbol in the image (arm-none-eabi-nm)
add_executable(rbslam_c_api_example main.c scenes.c console.c)
target_link_libraries(rbslam_c_api_example PRIVATE rbslam::c)
set_target_properties(rbslam_c_api_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(rbslam_c_api_example PRIVATE -Wall -Wextra -Werror -pedantic)
rbslam_relaxed(rbslam_c_api_example)  # the project's shared options (sanitizers when enabled)
if(RBSLAM_BARE_METAL)
  rbslam_target_executable(rbslam_c_api_example NO_HEAP)
  add_custom_command(TARGET rbslam_c_api_example POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:rbslam_c_api_example> VERBATIM)
  add_test(NAME c_api_example_no_heap COMMAND ${CMAKE_COMMAND}
    -DNM=${CMAKE_NM} -DIMAGE=$<TARGET_FILE:rbslam_c_api_example>
    -P ${PROJECT_SOURCE_DIR}/cmake/CheckNoHeapSymbols.cmake)
else()
  target_link_libraries(rbslam_c_api_example PRIVATE m)
endif()
add_test(NAME c_api_example COMMAND rbslam_c_api_example)
set_tests_properties(c_api_example PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed")
