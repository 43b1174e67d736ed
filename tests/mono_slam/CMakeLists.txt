rbslam_add_test_suite(mono_slam SOURCES
  mono_slam_math_test.cc
  mono_slam_test.cc
  DEPS rbslam::mono_slam
)
