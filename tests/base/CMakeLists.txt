rbslam_add_test_suite(base SOURCES
  alloc_guard_test.cc
  assert_test.cc
  object_pool_test.cc
  random_test.cc
  resampling_test.cc
  ring_buffer_test.cc
  shared_pool_test.cc
  span_test.cc
  static_vector_test.cc
  status_test.cc
  test_util.cc
  DEPS rbslam::base
)
