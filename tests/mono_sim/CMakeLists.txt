# The simulator lives in examples/mono_sim (configured after tests/), so its sources are
# compiled into this suite directly.
if(RBSLAM_BARE_METAL)
  return()
endif()
set(_sim ${PROJECT_SOURCE_DIR}/examples/mono_sim)
rbslam_add_test_suite(mono_sim SOURCES mono_sim_test.cc ${_sim}/src/scene.cc
  DEPS rbslam::base rbslam::geometry)
target_include_directories(rbslam_mono_sim_tests PRIVATE ${_sim}/include)
