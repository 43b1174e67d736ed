if(RBSLAM_BARE_METAL OR NOT TARGET rbslam::port_file)
  return()
endif()
find_package(PNG REQUIRED)   # the fixtures are encoded in the tests (port/file found both)
find_package(JPEG REQUIRED)
rbslam_add_test_suite(port_file SOURCES
  parse_number_test.cc
  line_reader_test.cc
  text_source_test.cc
  matches_reader_test.cc
  carmen_reader_test.cc
  breezy_reader_test.cc
  log_scan_stream_test.cc
  writers_test.cc
  real_logs_test.cc
  grid_export_test.cc
  jpeg_decoder_test.cc
  image_reader_test.cc
  sources_test.cc
  tsukuba_test.cc
  image_resize_test.cc
  real_images_test.cc
  DEPS rbslam::port_file PNG::PNG JPEG::JPEG
)
target_compile_definitions(rbslam_port_file_tests PRIVATE
  RBSLAM_TEST_MONO_DATA="${PROJECT_SOURCE_DIR}/tests/mono/data")
