# Tests of rbslam::port_v4l2 against the fake device (port/v4l2/testing), and the probe CLI.
if(RBSLAM_BARE_METAL OR NOT TARGET rbslam::port_v4l2)
  return()
endif()
rbslam_add_test_suite(port_v4l2 SOURCES
  camera_stream_test.cc
  camera_format_test.cc
  camera_fault_test.cc
  camera_mjpeg_test.cc
  DEPS rbslam::port_v4l2_testing
)
