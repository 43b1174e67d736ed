# The simulator lives in examples/mono_sim (configured after tests/): with the examples on, the
# suite links its library (CMake resolves the name at generate time); without them its source is
# compiled into the suite.
if(RBSLAM_BARE_METAL)
  return()
endif()
set(_sim ${PROJECT_SOURCE_DIR}/examples/mono_sim)
if(RBSLAM_BUILD_EXAMPLES)
  rbslam_add_test_suite(mono_sim SOURCES mono_sim_test.cc DEPS rbslam_mono_sim)
else()
  rbslam_add_test_suite(mono_sim SOURCES mono_sim_test.cc ${_sim}/src/scene.cc
    DEPS rbslam::base rbslam::geometry)
  target_include_directories(rbslam_mono_sim_tests PRIVATE ${_sim}/include)
endif()
