# The evaluator lives in examples/mono_eval (configured after tests/): with the examples on, the
# suite links its library (CMake resolves the name at generate time); without them its sources
# are compiled into the suite. The CLI cases (ctest eval_*) are in examples/mono_eval.
if(RBSLAM_BARE_METAL OR NOT TARGET rbslam::port_file)  # the readers go through port_file
  return()
endif()
set(_eval ${PROJECT_SOURCE_DIR}/examples/mono_eval)
set(_tests trajectory_io_test.cc associate_test.cc alignment_test.cc metrics_test.cc
    svg_plot_test.cc)
if(RBSLAM_BUILD_EXAMPLES)
  rbslam_add_test_suite(mono_eval SOURCES ${_tests} DEPS rbslam_mono_eval)
else()
  rbslam_add_test_suite(mono_eval SOURCES ${_tests}
    ${_eval}/src/trajectory_io.cc ${_eval}/src/landmark_io.cc ${_eval}/src/associate.cc
    ${_eval}/src/alignment.cc ${_eval}/src/metrics.cc ${_eval}/src/evaluate.cc
    ${_eval}/src/svg_plot.cc
    DEPS rbslam::base rbslam::geometry rbslam::port_file)
  target_include_directories(rbslam_mono_eval_tests PRIVATE ${_eval}/include)
endif()
target_compile_definitions(rbslam_mono_eval_tests PRIVATE
  RBSLAM_MONO_EVAL_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  RBSLAM_MONO_EVAL_TMP="${CMAKE_CURRENT_BINARY_DIR}")
