rbslam_add_test_suite(mono_slam SOURCES
  mono_slam_math_test.cc
  mono_slam_test.cc
  mono_slam_frames_test.cc
  DEPS rbslam::mono_slam
  SHARDS "circle=*circle*"
)
# Under emulation the statistical cases take minutes: cross targets run the quick cases only.
if(CMAKE_CROSSCOMPILING)
  target_compile_definitions(rbslam_mono_slam_tests PRIVATE RBSLAM_MONO_SLAM_QUICK=1)
endif()
