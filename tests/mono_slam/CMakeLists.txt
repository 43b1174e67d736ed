rbslam_add_test_suite(mono_slam SOURCES
  mono_slam_math_test.cc
  mono_slam_test.cc
  mono_slam_frames_test.cc
  DEPS rbslam::mono_slam
  SHARDS "circle=*circle*"
)
# Under emulation and at -O0 the statistical cases take minutes: cross targets and Debug builds
# run the quick cases only (host-release and host-asan run them all).
if(CMAKE_CROSSCOMPILING OR CMAKE_BUILD_TYPE STREQUAL "Debug")
  target_compile_definitions(rbslam_mono_slam_tests PRIVATE RBSLAM_MONO_SLAM_QUICK=1)
endif()
