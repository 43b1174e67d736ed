rbslam_add_test_suite(vision SOURCES
  feature_tracker_test.cc
  image_pyramid_test.cc
  lucas_kanade_test.cc
  shi_tomasi_test.cc
  DEPS rbslam::vision
)
